#!/usr/bin/python3
"""The thermodynamic-limit test of psi's tail (issue 17), from a tails preset's tables.

    tails.py PRESET_DIR

Writes PRESET_DIR/tables/tails.tsv (one row per sheared set), tails-verdict.tsv (one row per
packing fraction) and tails-elastic.tsv (one row per elastic set). Everything is computed from
edstat's tables (vacf, fit-tail, summary, parameters); the errors are delete-one-block
jackknife errors from the vacf table's replicates psi_jk1 .. psi_jkB, the intervals Student t
on B - 1 degrees of freedom.

The sheared ratio. R = psi(gamma-dot t = 3) / [psi(1) 3^(-3/2)]: psi at strain 3 over the t^(-3/2)
continuation from strain 1, with psi between two lags interpolated as a power law (linearly in
ln t where a value is not positive). R < 1 is a
decay faster than t^(-3/2) between strains 1 and 3; alpha_1_3 = 3/2 - ln R / ln 3 is the mean
exponent over that range.

The verdict, per packing fraction: "faster than t^-3/2 in the large-N limit" if at the largest N
R lies at least 3 sigma below 1 and the two largest N agree within 2 sigma (the difference of
their R within twice its combined error); "not decided: the box still matters" otherwise.

Box times. L/c with the adiabatic sound speed of the Carnahan-Starling fluid at the measured
temperature; t_nu = L^2 / (4 pi^2 (nu + D)), the decay time of the slowest transverse box mode,
with nu = eta / rho: under shear eta = -P_xy / gamma-dot (measured), at rest Enskog's.

The elastic baseline. alpha from edstat's fit of |psi| on the preset's window for the set; the
window rule [15 mean free times, min(L/c, t_nu)] recomputed from the measured mean free time
and D beside it. The amplitude: the least-squares factor k in psi = k psi_MC over the window,
weights 1/psi_err^2, with the mode-coupling tail psi_MC(t) = (2 / (3 n)) [4 pi (D + nu) t]^(-3/2)
(n the number density, D measured, nu Enskog's). Pass: |alpha - 3/2| <= 0.10 and |k - 1| <= 0.20.
"""
import math
import sys
from pathlib import Path

from hard_spheres import enskog_kinematic_viscosity, sound_crossing_time, transverse_mode_time
from tables import Table, make_list, pooled_record, run_parameters, set_members


def student_t975(dof):
    """The 97.5 % quantile of Student's t (Abramowitz & Stegun 26.7.5; within 3e-3 for dof >= 5, 1e-3 from 8)."""
    z = 1.959963984540054
    return (z + (z ** 3 + z) / (4 * dof) + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * dof ** 2)
            + (3 * z ** 7 + 19 * z ** 5 + 17 * z ** 3 - 15 * z) / (384 * dof ** 3))


class Replicates:
    """psi and its delete-one-block replicates of a vacf table, by lag."""

    def __init__(self, table, x):
        self.path = table.path
        self.x = table.column(x)
        self.err = table.column('psi_err')
        names = [n for n in table.names if n.startswith('psi_jk')]
        if len(names) < 2:
            raise SystemExit(f'{table.path}: fewer than two jackknife replicates (psi_jk1, psi_jk2, ...): no errors')
        self.columns = [table.column('psi')] + [table.column(n) for n in names]  # 0: all blocks

    def at(self, x):
        """psi at x between the two lags around it, for every replicate: ln psi linear in ln x (exact
        for a power law) where both values are positive, else psi linear in ln x."""
        k = next((i for i in range(1, len(self.x)) if self.x[i] >= x and self.x[i - 1] > 0), None)
        if k is None:
            raise SystemExit(f'{self.path}: its lags end before {x}, where the tails test reads psi')
        w = math.log(x / self.x[k - 1]) / math.log(self.x[k] / self.x[k - 1])

        def between(a, b):
            return a * (b / a) ** w if a > 0 and b > 0 else a + w * (b - a)
        return [between(c[k - 1], c[k]) for c in self.columns]


def jackknife(values):
    """(the all-blocks value, its jackknife error) from [all, replicate 1, ..., replicate B]."""
    replicates = values[1:]
    b = len(replicates)
    mean = sum(replicates) / b
    return values[0], math.sqrt((b - 1) / b * sum((v - mean) ** 2 for v in replicates))


def interval(value, error, replicates):
    half = student_t975(replicates - 1) * error
    return value - half, value + half


def pooled_summary(directory):
    rows = {r['run']: r for r in Table(directory / 'tables' / 'summary.tsv').records()}
    return {s: pooled_record([rows[r] for r in runs]) for s, runs in set_members(directory).items()}


def seed_mean_and_error(directory, runs, key):
    rows = {r['run']: r for r in Table(directory / 'tables' / 'summary.tsv').records()}
    values = [rows[r][key] for r in runs]
    mean = sum(values) / len(values)
    spread = math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1)) if len(values) > 1 else float('nan')
    return mean, spread / math.sqrt(len(values))


def sheared_rows(directory, summary, sheared):
    rows = []
    members = set_members(directory)
    parameters = run_parameters(directory)
    for s in sheared:
        run, box = summary[s], parameters[members[s][0]]
        phi, n, temperature, rate = run['phi'], int(run['N']), run['T'], run['shear_rate']
        pxy, pxy_err = seed_mean_and_error(directory, members[s], 'Pxy')
        eta = -pxy / rate
        nu = eta / box['number_density']
        psi = Replicates(Table(directory / 'tables' / f'vacf-{s}.tsv'), 'shear_strain')
        at1, at3 = psi.at(1.0), psi.at(3.0)
        if any(a == 0 for a in at1):
            raise SystemExit(f'tables/vacf-{s}.tsv: psi(1) is 0 in a replicate, so R is not defined')
        ratio = [b / (a * 3 ** -1.5) for a, b in zip(at1, at3)]
        alpha = [1.5 - math.log(r) / math.log(3) if r > 0 else float('nan') for r in ratio]
        r, r_err = jackknife(ratio)
        lo, hi = interval(r, r_err, len(ratio) - 1)
        a, a_err = jackknife(alpha)
        p1, p1_err = jackknife(at1)
        p3, p3_err = jackknife(at3)
        rows.append({
            'set': s, 'phi': phi, 'N': n, 'replicas': run['replicas'], 'blocks': len(ratio) - 1,
            'T_over_shear2': temperature / rate ** 2, 'D': run['D'],
            'Pxy_over_shear2': pxy / rate ** 2, 'Pxy_over_shear2_err': pxy_err / rate ** 2,
            'L': box['box_length'], 'L_over_c': sound_crossing_time(box, temperature) * rate,
            't_nu': transverse_mode_time(box, nu, run['D']) * rate,
            'psi_1': p1, 'psi_1_err': p1_err, 'psi_3': p3, 'psi_3_err': p3_err,
            'ratio': r, 'ratio_err': r_err, 'ratio_lo': lo, 'ratio_hi': hi,
            'alpha_1_3': a, 'alpha_1_3_err': a_err})
    return rows


# The rules: R at least BELOW_SIGMAS errors below 1 at the largest N, and the two largest N
# within AGREE_SIGMAS combined errors; the elastic baseline within ALPHA_TOLERANCE of 3/2 and
# AMPLITUDE_TOLERANCE of the mode-coupling amplitude. The table notes and the report quote these.
BELOW_SIGMAS, AGREE_SIGMAS = 3, 2
ALPHA_TOLERANCE, AMPLITUDE_TOLERANCE = 0.10, 0.20


def sigmas(difference, error):
    """difference / error, infinite (of the difference's sign) for an exact value."""
    if error > 0:
        return difference / error
    return 0.0 if difference == 0 else math.copysign(math.inf, difference)


def verdicts(rows):
    out = []
    for phi in sorted({r['phi'] for r in rows}):
        by_n = sorted((r for r in rows if r['phi'] == phi), key=lambda r: r['N'])
        largest = by_n[-1]
        below = sigmas(1 - largest['ratio'], largest['ratio_err'])
        if len(by_n) > 1:
            other = by_n[-2]
            apart = sigmas(abs(largest['ratio'] - other['ratio']), math.hypot(largest['ratio_err'], other['ratio_err']))
        else:
            other, apart = None, float('nan')
        decided = below >= BELOW_SIGMAS and apart <= AGREE_SIGMAS
        out.append({'phi': phi, 'N': largest['N'], 'ratio': largest['ratio'], 'ratio_err': largest['ratio_err'],
                    'sigmas_below_1': below, 'N_next': other['N'] if other else float('nan'),
                    'ratio_next': other['ratio'] if other else float('nan'),
                    'ratio_next_err': other['ratio_err'] if other else float('nan'),
                    'sigmas_apart': apart,
                    'verdict': 'faster than t^-3/2 in the large-N limit' if decided
                    else 'not decided: the box still matters'})
    return out


def elastic_rows(directory, summary, elastic):
    rows = []
    members, parameters = set_members(directory), run_parameters(directory)
    for s in elastic:
        run, box = summary[s], parameters[members[s][0]]
        phi, n, temperature = run['phi'], int(run['N']), run['T']
        nu = enskog_kinematic_viscosity(box, temperature)
        d = run['D']
        fit = Table(directory / 'tables' / f'fit-tail-{s}.tsv').records()[0]
        vacf = Table(directory / 'tables' / f'vacf-{s}.tsv')
        psi = Replicates(vacf, 't')
        density = box['number_density']

        def mode_coupling(t):
            return 2 / (3 * density) * (4 * math.pi * (d + nu) * t) ** -1.5

        inside = [k for k, t in enumerate(psi.x) if fit['t_min'] <= t <= fit['t_max'] and psi.err[k] > 0]
        weights = [1 / psi.err[k] ** 2 for k in inside]
        shape = [mode_coupling(psi.x[k]) for k in inside]
        norm = sum(w * m * m for w, m in zip(weights, shape))
        if not inside or norm == 0:
            raise SystemExit(f'tables/vacf-{s}.tsv: no lag with an error inside the fit window {fit["t_min"]} .. {fit["t_max"]}')
        factor = [sum(w * m * c[k] for w, m, k in zip(weights, shape, inside)) / norm for c in psi.columns]
        k_value, k_err = jackknife(factor)
        rule_to = min(sound_crossing_time(box, temperature), transverse_mode_time(box, nu, d))
        rows.append({
            'set': s, 'phi': phi, 'N': n, 'replicas': run['replicas'], 'D': d, 'nu_enskog': nu,
            'mean_free_time': run['mean_free_time'], 'L_over_c': sound_crossing_time(box, temperature),
            't_nu': transverse_mode_time(box, nu, d),
            'window_from': fit['t_min'], 'window_to': fit['t_max'],
            'rule_from': 15 * run['mean_free_time'], 'rule_to': rule_to,
            'alpha': fit['alpha'], 'alpha_err': fit['alpha_err'], 'alpha_lo': fit['alpha_lo'], 'alpha_hi': fit['alpha_hi'],
            'alpha_syst': fit['alpha_syst'], 'amplitude_ratio': k_value, 'amplitude_ratio_err': k_err,
            'passes': int(abs(fit['alpha'] - 1.5) <= ALPHA_TOLERANCE and abs(k_value - 1) <= AMPLITUDE_TOLERANCE)})
    return rows


def write(path, notes, rows):
    names = list(rows[0]) if rows else ['set']
    lines = [f'# {n}' for n in notes] + ['\t'.join(names)]
    for r in rows:
        lines.append('\t'.join(repr(v) if isinstance(v, float) else str(v) for v in r.values()))
    partial = path.with_suffix('.partial')
    partial.write_text('\n'.join(lines) + '\n')
    partial.replace(path)


def main():
    if len(sys.argv) != 2:
        raise SystemExit('usage: tails.py PRESET_DIR')
    directory = Path(sys.argv[1])
    summary = pooled_summary(directory)
    sheared = [s for s in make_list(directory, 'PRESET_SHEARED') if s in summary]
    elastic = [s for s in summary if s not in sheared]
    rows = sheared_rows(directory, summary, sheared)
    verdict_rows = verdicts(rows)
    baseline = elastic_rows(directory, summary, elastic)  # every row made before any table is written
    tables = directory / 'tables'
    source = 'written by study/tails.py from the vacf and summary tables'
    write(tables / 'tails.tsv', [
        f'psi under shear against N, one row per sheared set; {source}',
        'ratio = psi(strain 3) / (psi(strain 1) 3^-1.5), psi a power law between lags (linear in ln(strain) where not positive);'
        ' _err delete-one-block jackknife, _lo .. _hi 95 % (Student t); alpha_1_3 = 1.5 - ln(ratio) / ln 3',
        'L_over_c and t_nu = L^2 / (4 pi^2 (nu + D)) in strain, nu = -Pxy / (shear_rate rho); L, rho and c (at the '
        'measured T) from the parameters table; Pxy_over_shear2_err the standard error over the seeds'], rows)
    write(tables / 'tails-verdict.tsv', [
        f'the verdict per packing fraction; {source}',
        f'faster than t^-3/2 in the large-N limit: at the largest N the ratio is >= {BELOW_SIGMAS} sigma below 1 and the '
        f'two largest N agree within {AGREE_SIGMAS} sigma; otherwise not decided'], verdict_rows)
    write(tables / 'tails-elastic.tsv', [
        f'the elastic baseline, one row per set; {source} and the fit-tail tables',
        'alpha from edstat fit on the preset window (window_from .. window_to); rule_from .. rule_to = [15 mean free '
        'times, min(L/c, t_nu)] from the measured mean free time and D, nu_enskog Enskog; L, rho, c and nu (at the '
        'measured T) from the parameters table',
        'amplitude_ratio: least-squares k in psi = k (2/(3n)) [4 pi (D + nu) t]^-1.5 over the window, weights 1/psi_err^2, '
        f'jackknife error; passes: |alpha - 1.5| <= {ALPHA_TOLERANCE:.2f} and |k - 1| <= {AMPLITUDE_TOLERANCE:.2f}'],
        baseline)


if __name__ == '__main__':
    main()
