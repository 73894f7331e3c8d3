#!/usr/bin/python3
"""The tails analysis (study/tails.py) on tables whose answers are known: the ratio R and the mean
exponent of an exact power law, the jackknife error of block means, the verdict rule at its edges,
the mode-coupling amplitude, the box formulas at their limits, and a whole run of tails.py on a
synthetic preset directory (every table complete, every row present).

    test_tails.py STUDY_DIR   (exit 1 on a failure)
"""
import math
import random
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

STUDY = Path(sys.argv.pop(1)).resolve() if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent / 'study'
sys.path.insert(0, str(STUDY))

import hard_spheres  # noqa: E402
import tails  # noqa: E402
from tables import Table  # noqa: E402

BLOCKS = 20


def lags():
    """Multiple-tau lags like edstat's: 0.005 .. about 40, 16 points then 8 per doubling."""
    out = [0.005 * j for j in range(1, 16)]
    w = 1
    while out[-1] < 40:
        w *= 2
        out += [0.005 * w * j for j in range(8, 16)]
    return out


def block_replicates(block_values):
    """[mean of all blocks, delete-one means]: what the vacf table's psi, psi_jk1 .. carry."""
    b = len(block_values)
    total = sum(block_values)
    return [total / b] + [(total - v) / (b - 1) for v in block_values]


def vacf_text(x_name, xs, psi_blocks):
    """A vacf table: psi, psi_err and the replicates psi_jk1 .. psi_jkB at each lag."""
    names = ['t', 'shear_strain', 'psi', 'psi_err'] + [f'psi_jk{k + 1}' for k in range(BLOCKS)]
    lines = ['# state point: N = 500, phi = 0.5', '\t'.join(names)]
    for x, blocks in zip(xs, psi_blocks):
        reps = block_replicates(blocks)
        _, err = tails.jackknife(reps)
        row = [x, x if x_name == 'shear_strain' else 0.0, reps[0], err] + reps[1:]
        lines.append('\t'.join(repr(v) for v in row))
    return '\n'.join(lines) + '\n'


def power_law_blocks(xs, amplitude, alpha, noise, rng):
    return [[amplitude * x ** -alpha * (1 + noise * rng.gauss(0, 1)) for _ in range(BLOCKS)] for x in xs]


# A parameters row (edstat summary --parameters) as the box times read it: phi = 0.2 and N = 4000, its
# values from common/hard_spheres.hpp at T = 1 (the formulas are tested there, in analysis_tests).
PARAMETERS_020 = {'box_length': 21.878096788957755, 'number_density': 0.3819718634205488,
                  'sound_speed_T1': 2.9276207988171326, 'nu_enskog_T1': 0.9686235558717896}


class Formulas(unittest.TestCase):
    def test_box_times_scale_with_temperature_and_size(self):
        p = PARAMETERS_020
        # Sound crosses the box in L / c, and c grows as sqrt(T).
        self.assertAlmostEqual(hard_spheres.sound_crossing_time(p), p['box_length'] / p['sound_speed_T1'], places=12)
        self.assertAlmostEqual(hard_spheres.sound_crossing_time(p, 4.0), hard_spheres.sound_crossing_time(p) / 2, places=12)
        self.assertAlmostEqual(hard_spheres.enskog_kinematic_viscosity(p, 4.0), 2 * p['nu_enskog_T1'], places=12)
        # t_nu scales as L^2.
        bigger = dict(p, box_length=2 * p['box_length'])
        self.assertAlmostEqual(hard_spheres.transverse_mode_time(bigger, 1.0, 0.1) /
                               hard_spheres.transverse_mode_time(p, 1.0, 0.1), 4.0, places=9)

    def test_student_t(self):
        for dof, quantile in ((5, 2.5706), (9, 2.2622), (19, 2.0930), (49, 2.0096)):
            self.assertAlmostEqual(tails.student_t975(dof), quantile, delta=4e-3)

    def test_jackknife_of_block_means_is_their_standard_error(self):
        rng = random.Random(3)
        blocks = [rng.gauss(1, 0.3) for _ in range(BLOCKS)]
        mean = sum(blocks) / BLOCKS
        sd = math.sqrt(sum((b - mean) ** 2 for b in blocks) / (BLOCKS - 1))
        value, err = tails.jackknife(block_replicates(blocks))
        self.assertAlmostEqual(value, mean, places=12)
        self.assertAlmostEqual(err, sd / math.sqrt(BLOCKS), places=12)


class Verdict(unittest.TestCase):
    @staticmethod
    def rows(large, large_err, small, small_err):
        return [{'phi': 0.5, 'N': 4000, 'ratio': small, 'ratio_err': small_err},
                {'phi': 0.5, 'N': 32000, 'ratio': large, 'ratio_err': large_err}]

    def verdict(self, *args):
        return tails.verdicts(self.rows(*args))[0]['verdict']

    def test_edges(self):
        # 5 sigma below 1, 0.71 sigma from the next N: decided.
        self.assertTrue(self.verdict(0.5, 0.1, 0.6, 0.1).startswith('faster'))
        # 2.9 sigma below 1: not decided, however close the sizes.
        self.assertTrue(self.verdict(0.71, 0.1, 0.71, 0.1).startswith('not decided'))
        # 5 sigma below 1 but the sizes 2.1 combined sigma apart: the box still matters.
        self.assertTrue(self.verdict(0.5, 0.1, 0.5 + 2.1 * math.sqrt(2) * 0.1, 0.1).startswith('not decided'))
        # A single size cannot show that the sizes agree.
        one = tails.verdicts(self.rows(0.5, 0.1, 0.5, 0.1)[1:])[0]
        self.assertTrue(one['verdict'].startswith('not decided'))


class Tables(unittest.TestCase):
    """tails.py end to end on a synthetic preset: two sheared sets with exact power laws, one elastic."""

    ALPHA = {'sheared-a-n500': 2.5, 'sheared-a-n4000': 1.5}

    def setUp(self):
        self.dir = Path(tempfile.mkdtemp(prefix='test_tails.'))
        (self.dir / 'tables').mkdir()
        rng = random.Random(11)
        xs = lags()
        sets = {'sheared-a-n500': 500, 'sheared-a-n4000': 4000, 'elastic-b': 4000}
        (self.dir / 'sets.tsv').write_text('# run, set\n' + ''.join(f'{s}-r{k}\t{s}\n' for s in sets for k in (1, 2)))
        (self.dir / 'preset.mk').write_text('PRESET_SHEARED := sheared-a-n500 sheared-a-n4000\n')
        names = ['run', 'phi', 'N', 'seed', 'T', 'shear_rate', 'Pxy', 'D', 'mean_free_time']
        rows = []
        for s, n in sets.items():
            for k in (1, 2):
                sheared = s.startswith('sheared')
                rows.append([f'{s}-r{k}', 0.5 if sheared else 0.2, n, k, 1.0, 1.0 if sheared else 0.0,
                             -4.0 + 0.1 * k if sheared else 0.0, 0.05 if sheared else 0.375, 0.02 if sheared else 0.21])
        (self.dir / 'tables' / 'summary.tsv').write_text(
            '\t'.join(names) + '\n' + ''.join('\t'.join(str(v) for v in r) + '\n' for r in rows))
        # The parameters: the box of N spheres at phi, the phi = 0.2 values of PARAMETERS_020 (the
        # sheared sets' number density is all tails.py reads of theirs).
        keys = ['run', 'N', 'seed', 'blocks'] + list(PARAMETERS_020)
        # A box a part in 10^12 off (N pi / 6 phi)^(1/3), as a file start's can be: the run's own must be used.
        params = [[r[0], r[2], r[3], BLOCKS, (r[2] * math.pi / (6 * r[1])) ** (1 / 3) * (1 + 2 ** -40), 6 * r[1] / math.pi,
                   PARAMETERS_020['sound_speed_T1'], PARAMETERS_020['nu_enskog_T1']] for r in rows]
        (self.dir / 'tables' / 'parameters.tsv').write_text(
            '\t'.join(keys) + '\n' + ''.join('\t'.join(str(v) for v in r) + '\n' for r in params))
        for s, alpha in self.ALPHA.items():
            (self.dir / 'tables' / f'vacf-{s}.tsv').write_text(
                vacf_text('shear_strain', xs, power_law_blocks(xs, 0.01, alpha, 0.0, rng)))
        # The elastic set: psi = 0.75 psi_MC with 1 % noise per block.
        nu = hard_spheres.enskog_kinematic_viscosity(PARAMETERS_020)
        mc = [2 / (3 * 6 * 0.2 / math.pi) * (4 * math.pi * (0.375 + nu) * x) ** -1.5 for x in xs]
        blocks = [[0.75 * m * (1 + 0.01 * rng.gauss(0, 1)) for _ in range(BLOCKS)] for m in mc]
        (self.dir / 'tables' / 'vacf-elastic-b.tsv').write_text(vacf_text('t', xs, blocks))
        fit_names = ['alpha', 'alpha_err', 'alpha_lo', 'alpha_hi', 'alpha_syst', 't_min', 't_max']
        (self.dir / 'tables' / 'fit-tail-elastic-b.tsv').write_text(
            '\t'.join(fit_names) + '\n' + '\t'.join(str(v) for v in (1.52, 0.02, 1.48, 1.56, 0.05, 3.2, 7.5)) + '\n')
        subprocess.run([sys.executable, str(STUDY / 'tails.py'), str(self.dir)], check=True)

    def tearDown(self):
        shutil.rmtree(self.dir)

    def test_exact_power_laws(self):
        rows = {r['set']: r for r in Table(self.dir / 'tables' / 'tails.tsv').records()}
        self.assertEqual(set(rows), set(self.ALPHA))
        for s, alpha in self.ALPHA.items():
            # psi is a power law and is interpolated as one: R exact to round-off.
            self.assertAlmostEqual(rows[s]['ratio'], 3 ** (1.5 - alpha), delta=1e-12)
            self.assertAlmostEqual(rows[s]['alpha_1_3'], alpha, delta=1e-12)
            self.assertLess(rows[s]['ratio_err'], 1e-12)  # noise-free blocks
            self.assertAlmostEqual(rows[s]['Pxy_over_shear2'], -3.85, places=12)
            self.assertAlmostEqual(rows[s]['Pxy_over_shear2_err'], 0.05, places=12)  # (0.1 / sqrt 2) / sqrt 2
            box = Table(self.dir / 'tables' / 'parameters.tsv').records()
            self.assertEqual(rows[s]['L'], next(p['box_length'] for p in box if p['run'] == s + '-r1'))

    def test_verdict_rows(self):
        verdict = Table(self.dir / 'tables' / 'tails-verdict.tsv').records()
        self.assertEqual(len(verdict), 1)
        self.assertEqual(int(verdict[0]['N']), 4000)
        self.assertEqual(int(verdict[0]['N_next']), 500)

    def test_mode_coupling_amplitude(self):
        (row,) = Table(self.dir / 'tables' / 'tails-elastic.tsv').records()
        # 1 % noise per block over the window's lags: the factor within a few of its jackknife errors.
        self.assertLess(abs(row['amplitude_ratio'] - 0.75), 4 * row['amplitude_ratio_err'] + 1e-9)
        self.assertGreater(row['amplitude_ratio_err'], 0)
        self.assertEqual(row['passes'], 0)  # the amplitude is 25 % off: the baseline fails
        self.assertAlmostEqual(row['rule_from'], 15 * 0.21, places=12)


if __name__ == '__main__':
    unittest.main()
