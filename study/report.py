#!/usr/bin/python3
"""Fills the report template (study/report.md) with numbers from a preset's tables.

    report.py TEMPLATE PRESET_DIR PRESET_NAME OUTPUT.md [--shown DIR ...]

The template's `{{key}}` placeholders are replaced by values computed here from the tables in
PRESET_DIR/tables (what each run was made with from tables/parameters.tsv); `{{table:name}}` by a Markdown table.
A placeholder this script cannot fill is an error: no number in the report is typed by hand.
The claims of the paper are judged here, each with the rule used stated beside the verdict; the
methods preset's sections come from methods_report.py, the tails preset's from tails_report.py
(each "Not built" without its directory), tables are read by tables.py.
"""
import argparse
import math
import re
import subprocess
from pathlib import Path

from hard_spheres import sound_crossing_time
from experiment_report import Experiment
from methods_report import Methods
from tails_report import Tails
from tables import (Table, ladder_groups, make_list, markdown_table, number, phi_text, pooled_record, run_parameters,
                    set_members, with_error)


class Study:
    def __init__(self, directory, preset, methods=None, tails=None, experiment=None):
        self.dir = Path(directory)
        self.experiment = Experiment(experiment) if Experiment.built(experiment) else None
        self.preset = preset
        self.methods = Path(methods) if methods else None
        self.tails = Tails(tails) if Tails.built(tails) else None
        tables = self.dir / 'tables'
        # Tables are per set (a state point: one run, or replicas pooled); summary rows per run.
        self.members = set_members(self.dir)
        self.fluid_only = set(make_list(self.dir, 'PRESET_FLUID_ONLY'))
        self.run_summary = {r['run']: r for r in Table(tables / 'summary.tsv').records()}
        run_timing = {r['run']: r for r in Table(tables / 'timing.tsv').records()}
        self.summary = {s: dict(pooled_record([self.run_summary[r] for r in m]), run=s)
                        for s, m in self.members.items() if m[0] in self.run_summary}
        self.timing = {s: pooled_record([run_timing[r] for r in self.members[s]]) for s in self.summary}
        self.runs = sorted(self.summary, key=lambda r: (self.summary[r]['shear_rate'] > 0, self.summary[r]['phi'],
                                                        r in self.fluid_only))
        self.sheared = [r for r in self.runs if self.summary[r]['shear_rate'] > 0]
        self.elastic = [r for r in self.runs if r not in self.sheared]
        self.vacf = {r: Table(tables / f'vacf-{r}.tsv') for r in self.runs}
        self.msd = {r: Table(tables / f'msd-{r}.tsv') for r in self.runs}
        self.q6 = {r: {row['plane']: row for row in Table(tables / f'q6-{r}.tsv').records()} for r in self.runs}
        self.fit_exp = {r: Table(tables / f'fit-exp-{r}.tsv') for r in self.sheared}
        self.fit_power = {r: Table(tables / f'fit-power-{r}.tsv') for r in self.sheared}
        self.fit_tail = {r: Table(tables / f'fit-tail-{r}.tsv') for r in self.elastic}
        every = run_parameters(self.dir)
        self.parameters = {r: every[self.members[r][0]] for r in self.runs}  # a set's runs share them but the seed

    def is_crystal(self, r):
        """A set whose tables show a crystal: a final state with Q6 above 0.2, unless only the fluid's
        blocks were pooled."""
        return r not in self.fluid_only and self.summary[r]['crystallised'] == 1

    # ---- measurements used by the claims

    # A negative region: psi below -0.01 (one percent of psi(0)) and four errors below zero. Both:
    # among some 200 lags, a 10-block error alone would flag noise around zero now and then
    # (Student's t tails), and the cage reversal of the dense elastic fluid is 10 times deeper.
    NEGATIVE_RULE = '$\\psi < -0.01$ and $< -4\\sigma$ at some lag'

    def negative_region(self, run, depth=0.01, sigmas=4.0, column='psi'):
        """The first lag of a negative region (None if there is none), and the most negative psi."""
        v = self.vacf[run]
        t, psi, err = v.column('t'), v.column(column), v.column(column + '_err')
        first = next((t[k] for k in range(len(t)) if psi[k] < -depth and psi[k] < -sigmas * err[k]), None)
        k_min = min(range(len(t)), key=lambda k: psi[k])
        return first, psi[k_min], err[k_min], t[k_min]

    def msd_slopes(self, run, from_strain=1.0, max_relative_error=0.1):
        """Mean local slope of each MSD over strains >= from_strain where the MSD error is small."""
        m = self.msd[run]
        strain = m.column('shear_strain')
        out = {}
        for axis in 'xyz':
            msd, err, slope = m.column(f'msd_{axis}'), m.column(f'msd_{axis}_err'), m.column(f'slope_{axis}')
            picked = [slope[k] for k in range(len(strain))
                      if strain[k] >= from_strain and msd[k] > 0 and err[k] < max_relative_error * msd[k]
                      and math.isfinite(slope[k])]
            out[axis] = (sum(picked) / len(picked), min(picked), max(picked), len(picked)) if picked else None
        return out

    def decay_strain(self, run, column):
        """The strain where psi_ii first falls below 1/e (linear interpolation between lags)."""
        v = self.vacf[run]
        x, y = v.column('shear_strain'), v.column(column)
        for k in range(1, len(x)):
            if y[k] < math.exp(-1):
                return x[k - 1] + (math.exp(-1) - y[k - 1]) * (x[k] - x[k - 1]) / (y[k] - y[k - 1])
        return float('nan')

    # ---- the values the template names

    def values(self):
        every_run = [run for r in self.runs for run in self.members[r]]
        v = {'preset': self.preset, 'runs': str(len(every_run)), 'sets': str(len(self.runs))}
        wall = sum(self.timing[r]['wall_s'] for r in self.runs)
        v['cpu_minutes'] = number(wall / 60)
        collisions = sum((self.parameters[r]['production'] + self.parameters[r]['equilibration'])
                         * self.parameters[r]['N'] * len(self.members[r]) for r in self.runs)
        v['total_collisions'] = number(collisions)
        v['mean_speed'] = number(collisions / wall)
        protocol = [r for r in self.runs if r not in self.fluid_only]
        first = self.parameters[protocol[0] if protocol else self.runs[0]]
        v['N'] = str(first['N'])
        v['replicas'] = str(len(self.members[protocol[0] if protocol else self.runs[0]]))
        v['equilibration'] = number(first['equilibration'])
        v['production'] = number(first['production'])
        v['blocks'] = str(first['blocks'])
        v['interval'] = number(first['interval'])
        v['engine_line'] = self.engine_line()
        crystals = [r for r in self.runs if self.is_crystal(r)]
        v['crystallised_runs'] = ', '.join(crystals) if crystals else 'none'
        fluid = [r for r in self.runs if r in self.fluid_only]
        if fluid:
            c = self.parameters[fluid[0]]
            v['fluid_sets'] = ', '.join(fluid)
            v['fluid_N'] = str(c['N'])
            v['fluid_replicas'] = str(len(self.members[fluid[0]]))
            v['fluid_equilibration'] = number(c['equilibration'])
            v['fluid_production'] = number(c['production'])
            v['fluid_blocks'] = '; '.join(
                f"{r}: {int(self.summary[r]['fluid_blocks'])} of {c['blocks'] * len(self.members[r])}"
                for r in fluid)
        else:
            for key in ('fluid_sets', 'fluid_N', 'fluid_replicas', 'fluid_equilibration', 'fluid_production', 'fluid_blocks'):
                v[key] = '--'
        return v

    def engine_line(self):
        """The engine version every run file records (/parameters/engine_version), and the date of
        that commit when git knows it: the report's date is that of the code that made its data."""
        import h5py
        versions = set()
        for r in self.runs:
            for member in self.members[r]:
                with h5py.File(self.dir / 'runs' / f'{member}.h5', 'r') as run:
                    versions.add(run['parameters/engine_version'][()].decode())
        line = 'engine edsim ' + ', '.join(sorted(versions))
        commit = sorted(versions)[0].split('-dirty')[0].split('-')[-1].removeprefix('g')
        try:
            date = subprocess.run(['git', 'show', '-s', '--format=%cs', commit], capture_output=True, text=True,
                                  cwd=Path(__file__).parent, timeout=10).stdout.strip()
        except (OSError, subprocess.TimeoutExpired):
            date = ''
        return line + (f' of {date}' if date else '')

    # ---- the tables the template places

    def seeds(self, r):
        seeds = self.summary[r]['seeds']
        return str(seeds[0]) if len(seeds) == 1 else f'{seeds[0]}–{seeds[-1]}'

    def table_runs(self):
        rows = []
        for r in self.runs:
            s, c, t = self.summary[r], self.parameters[r], self.timing[r]
            rows.append([r, phi_text(s), number(s['restitution']), number(s['shear_rate']), int(s['N']),
                         self.seeds(r), c['start'], number(c['equilibration']),
                         number(c['production']), number(c['interval']), number(t['wall_s']),
                         number(t['collisions_per_s'])])
        return markdown_table(['set', '$\\phi$', '$e$', '$\\dot\\gamma$', 'N', 'seeds', 'start', 'equil.', 'prod.',
                               'sample $\\Delta t$', 'wall s', 'coll./s'], rows)

    def table_summary(self):
        rows = []
        for r in self.runs:
            s = self.summary[r]
            blocks = self.parameters[r]['blocks'] * s['replicas']
            rows.append([r + ('$^\\ddagger$' if r in self.fluid_only else ''), number(s['T']), number(s['T_over_shear2']),
                         number(s['Z']), number(s['Z_CS']),
                         number(s['Pxy']), number(s['collision_rate']),
                         number(s['D']) + ('$^\\dagger$' if self.is_crystal(r) else ''), number(s['Q6']),
                         'yes' if self.is_crystal(r) else 'no',
                         f"{int(s['fluid_blocks'])}/{int(blocks)}" if r in self.fluid_only else 'all', int(s['overlaps'])])
        return markdown_table(['set', '$T$', '$T/\\dot\\gamma^2$', '$Z$', '$Z_{CS}$', '$P_{xy}$', 'coll. rate',
                               '$D$', '$Q_6$', 'crystal', 'blocks used', 'overlaps'], rows)

    @staticmethod
    def interval(fit, name):
        """The 95 % interval from the data widened by the window systematic, as text and as bounds."""
        low = fit.first(f'{name}_lo') - fit.first(f'{name}_syst')
        high = fit.first(f'{name}_hi') + fit.first(f'{name}_syst')
        return f'{number(low)} .. {number(high)}', low, high

    @staticmethod
    def power_law_range(fit):
        if fit.first('power_law') == 1:
            return f"{number(fit.first('flat_from'))} .. {number(fit.first('flat_to'))}"
        return 'none'

    def table_fits(self):
        rows = []
        for r in self.sheared:
            e, p = self.fit_exp[r], self.fit_power[r]
            rows.append([r, with_error(e.first('tau'), e.first('tau_err')), self.interval(e, 'tau')[0],
                         with_error(p.first('alpha'), p.first('alpha_err')), self.interval(p, 'alpha')[0],
                         self.power_law_range(p), f"{number(e.first('t_min'))} .. {number(e.first('t_max'))}"])
        return markdown_table(['set', '$\\tau$ (strain)', '95 % + syst.', '$\\alpha$', '95 % + syst.',
                               'power-law range', 'window ($\\dot\\gamma t$)'], rows)

    def table_tails(self):
        rows = []
        for r in self.elastic:
            f = self.fit_tail[r]
            alpha, err = f.first('alpha'), f.first('alpha_err')
            rows.append([r, with_error(alpha, err), self.interval(f, 'alpha')[0], self.power_law_range(f),
                         f"{number(f.first('t_min'))} .. {number(f.first('t_max'))}",
                         number(sound_crossing_time(self.parameters[r]), 2)])
        return markdown_table(['set', '$\\alpha$ of $|\\psi| \\propto t^{-\\alpha}$', '95 % + syst.',
                               'power-law range', 'window ($t/\\tau$)', '$L/c$ ($\\tau$)'], rows)

    def table_q6(self):
        rows = []
        for r in self.runs:
            q = self.q6[r]
            rows.append([r] + [x for plane in ('xz', 'xy') for x in
                               (with_error(q[plane]['q6'], q[plane]['q6_err']), number(q[plane]['q6_random']),
                                with_error(q[plane]['psi6_squared'], q[plane]['psi6_squared_err']))]
                        + [with_error(q['xz']['layering_peak'], q['xz']['layering_peak_err']), number(self.summary[r]['Q6'])])
        return markdown_table(['set', '$q_6$ x-z', 'random', '$\\psi_6^2$ x-z', '$q_6$ x-y', 'random', '$\\psi_6^2$ x-y',
                               'layering', 'global $Q_6$'], rows)

    def table_claims(self):
        """One row per claim of the paper: the measured value at each phi, a verdict, the rule."""
        rows = []

        def claim(text, runs, measure, test, rule, untestable=lambda r: None):
            # measure(run) -> text shown for that phi; test(run) -> True where the claim holds;
            # untestable(run) -> the reason the data cannot judge it there, or None
            phis = [phi_text(self.summary[r]) for r in runs]

            def label(r):  # phi, and the set's name where two sets share it
                return phi_text(self.summary[r]) + (f' ({r})' if phis.count(phi_text(self.summary[r])) > 1 else '')

            shown = '; '.join(f'{label(r)}: {measure(r)}' for r in runs)
            reasons = {r: untestable(r) for r in runs}
            judged = [r for r in runs if reasons[r] is None]
            failing = [label(r) for r in judged if not test(r)]
            if not judged:
                verdict = 'untestable here: ' + '; '.join(sorted(set(reasons.values())))
            elif failing:
                verdict = f"differs at $\\phi$ = {', '.join(failing)}"
            else:
                verdict = 'supported'
            if judged and len(judged) < len(runs):
                verdict += ' (untestable at $\\phi$ = ' + ', '.join(label(r) for r in runs if reasons[r] is not None) + ')'
            rows.append([text, shown, verdict, rule])

        def phi_of(r):
            return self.summary[r]['phi']

        def first_negative(r):
            return self.negative_region(r)[0]

        def crystal(r):
            return 'a crystal (the paper\'s FCC start)' if self.is_crystal(r) else None

        def no_power_law(fit):
            return None if fit.first('power_law') == 1 else 'no power-law range in the window'

        def crystal_or_no_power_law(r):
            return crystal(r) or no_power_law(self.fit_tail[r])

        # The elastic claims are judged on the fluid: the paper's FCC sets at phi >= 0.5 are crystals
        # (untestable there); the fluid sets (compressed starts, fluid blocks only) stand in for them.
        dilute = [r for r in self.elastic if phi_of(r) < 0.4 - 1e-9]
        dense = [r for r in self.elastic if phi_of(r) >= 0.4 - 1e-9]
        if dilute:
            claim('elastic, $\\phi = 0.2$: $\\psi$ stays positive', dilute,
                  lambda r: f'min $\\psi$ = {with_error(*self.negative_region(r)[1:3])}',
                  lambda r: first_negative(r) is None, 'no negative region: not ' + self.NEGATIVE_RULE)
        if dense:
            claim('elastic, $\\phi \\ge 0.4$: $\\psi$ turns negative (cage)', dense,
                  lambda r: 'never' if first_negative(r) is None else f'from $t = {number(first_negative(r))}$',
                  lambda r: first_negative(r) is not None, 'a negative region: ' + self.NEGATIVE_RULE, crystal)
        fluid_dense = [r for r in dense if not self.is_crystal(r)]
        caged = [r for r in fluid_dense if first_negative(r) is not None]
        if len(caged) > 1:
            times = [self.negative_region(r)[3] for r in caged]
            earlier = {r: k == 0 or times[k] <= times[k - 1] for k, r in enumerate(caged)}
            claim('elastic: the negative peak comes earlier as $\\phi$ grows', caged,
                  lambda r: f'$t = {number(self.negative_region(r)[3])}$', lambda r: earlier[r],
                  'time of the most negative $\\psi$ falls with $\\phi$ (fluid sets with a negative region)')
        if self.elastic:
            claim('elastic: $|\\psi| \\propto t^{-3/2}$ at long times', self.elastic,
                  lambda r: f"$\\alpha$ in {self.interval(self.fit_tail[r], 'alpha')[0]}",
                  lambda r: self.interval(self.fit_tail[r], 'alpha')[1] <= 1.5 <= self.interval(self.fit_tail[r], 'alpha')[2],
                  '3/2 inside the 95 % interval of $\\alpha$ (jackknife refits, Student $t$) widened by the window '
                  'systematic, where the local exponent is flat over half a decade', crystal_or_no_power_law)
        # Williams, Snook & van Megen, PRL 96, 087801 (2006): above freezing (phi > 0.494) the Alder
        # tail is gone and psi has a negative tail, |psi| ~ t^(-5/2) (the Lorentz-gas tail).
        above_freezing = [r for r in fluid_dense if phi_of(r) > 0.494]
        if above_freezing:
            def late_sign(r):
                v = self.vacf[r]
                t, psi, err = v.column('t'), v.column('psi'), v.column('psi_err')
                late = [k for k in range(len(t)) if 1.0 <= t[k] <= 3.0 and abs(psi[k]) > 2 * err[k]]
                return ('negative' if all(psi[k] < 0 for k in late) else 'mixed' if any(psi[k] < 0 for k in late)
                        else 'positive') if late else 'indistinguishable from 0'

            def too_noisy(r):
                return 'within 2 errors of 0 on $1 \\le t/\\tau \\le 3$' if late_sign(r) == 'indistinguishable from 0' else None

            claim('Williams et al. (2006), not the paper: above freezing $\\psi$ ends in a negative tail', above_freezing,
                  lambda r: ('never negative' if first_negative(r) is None else f'$\\psi < 0$ from $t = {number(first_negative(r))}$')
                  + f'; on $1 \\le t \\le 3$: {late_sign(r)}',
                  lambda r: late_sign(r) == 'negative',
                  '$\\psi$ negative at every lag of $1 \\le t/\\tau \\le 3$ where it stands 2 errors from 0', too_noisy)
            claim('Williams et al. (2006): that tail is $|\\psi| \\propto t^{-5/2}$', above_freezing,
                  lambda r: f"$\\alpha$ in {self.interval(self.fit_tail[r], 'alpha')[0]}",
                  lambda r: self.interval(self.fit_tail[r], 'alpha')[1] <= 2.5 <= self.interval(self.fit_tail[r], 'alpha')[2],
                  '5/2 inside the interval of $\\alpha$, where the local exponent is flat (as for 3/2)',
                  lambda r: no_power_law(self.fit_tail[r]))
        if self.sheared:
            components = ('psi', 'psi_xx', 'psi_yy', 'psi_zz')
            claim('sheared: $\\psi$ shows no negative region', self.sheared,
                  lambda r: 'min ' + '/'.join(number(self.negative_region(r, column=c)[1]) for c in components),
                  lambda r: all(self.negative_region(r, column=c)[0] is None for c in components),
                  'no negative region in $\\psi$, $\\psi_{xx}$, $\\psi_{yy}$, $\\psi_{zz}$: not ' + self.NEGATIVE_RULE)
            claim('sheared: $\\psi$ decays faster than $t^{-3/2}$', self.sheared,
                  lambda r: f"$\\alpha$ in {self.interval(self.fit_power[r], 'alpha')[0]}",
                  lambda r: self.interval(self.fit_power[r], 'alpha')[1] > 1.5,
                  'the 95 % interval of $\\alpha$ widened by the window systematic lies above 3/2, where the '
                  'local exponent is flat over half a decade',
                  lambda r: no_power_law(self.fit_power[r]))
            claim('sheared: the tail is closer to exponential than to a power law', self.sheared,
                  lambda r: 'power-law range ' + self.power_law_range(self.fit_power[r]),
                  lambda r: False,
                  'needs a model comparison valid on lag-correlated data; AIC is not, and a correlated '
                  '$\\chi^2$ needs more blocks than lags in the window',
                  lambda r: 'no valid model comparison with these blocks')

            def strains(r):
                return {c: self.decay_strain(r, f'psi_{c}') for c in ('xx', 'yy', 'zz')}

            def spread(r):
                values = strains(r).values()
                return (max(values) - min(values)) / (sum(values) / 3)

            claim('sheared: $\\psi_{xx} \\approx \\psi_{yy} \\approx \\psi_{zz}$', self.sheared,
                  lambda r: '1/e at ' + '/'.join(number(v) for v in strains(r).values()),
                  lambda r: spread(r) < 0.2, 'strains where $\\psi_{ii} = 1/e$ within 20 % of their mean')

            def slopes(r):
                return self.msd_slopes(r)

            claim('sheared: MSD slope $\\to 1$ for $\\dot\\gamma t > 1$ in x, y, z', self.sheared,
                  lambda r: 'run too short' if any(v is None for v in slopes(r).values())
                  else '/'.join(number(v[0]) for v in slopes(r).values()),
                  lambda r: all(v is not None and abs(v[0] - 1) < 0.1 for v in slopes(r).values()),
                  'mean local slope (x/y/z) for $\\dot\\gamma t \\ge 1$ within 0.1 of 1')

            # |<e^{6i theta}>|^2 without its noise term (psi6_squared). In a slab of L^2 a liquid's own
            # bond-order correlations (a few d) leave psi6^2 of order (xi/L)^2, far above the paper's
            # 0.03^2, so the sheared value is judged against the elastic fluid at the same phi: shear
            # must not add order. Where that reference crystallised (or is missing) it is untestable.
            def psi6(r, p):
                q = self.q6[r][p]
                return q['psi6_squared'], q['psi6_squared_err']

            # psi6^2 depends on the slab's area, so the reference must also have the same N; a fluid
            # one if there is one.
            def reference(r):
                same = [e for e in self.elastic if abs(phi_of(e) - phi_of(r)) < 1e-9
                        and self.summary[e]['N'] == self.summary[r]['N']]
                return min(same, key=self.is_crystal) if same else None

            def psi6_text(r):
                ref = reference(r)
                return '/'.join(with_error(*psi6(r, p)) for p in ('xz', 'xy')) + (
                    ' (at rest ' + '/'.join(with_error(*psi6(ref, p)) for p in ('xz', 'xy')) + ')' if ref else '')

            def no_fluid_reference(r):
                ref = reference(r)
                if ref is None:
                    return 'no elastic run at that $\\phi$ and N'
                return 'the elastic run at that $\\phi$ and N is a crystal' if self.is_crystal(ref) else None

            claim('sheared: no planar hexagonal order ($q_6 < 0.03$)', self.sheared, psi6_text,
                  lambda r: all(psi6(r, p)[0] - psi6(reference(r), p)[0] < 3 * math.hypot(psi6(r, p)[1], psi6(reference(r), p)[1])
                                for p in ('xz', 'xy')),
                  'the unbiased $\\psi_6^2 = (|\\sum e^{6i\\theta}|^2 - B)/(B(B-1))$ over Delaunay bonds (x-z/x-y) no more '
                  'than 3 errors above that of the elastic fluid at the same $\\phi$ (a slab of $L^2$ cannot show '
                  '$|\\psi_6| < 0.03$ even for a liquid)', no_fluid_reference)

            def layered(r):
                q = self.q6[r]['xz']
                return q['layering_peak'] > 0.2 and q['layering_sigmas'] > 5

            claim('sheared: no layering across the gradient', self.sheared,
                  lambda r: f"peak of $\\rho(y)/\\bar\\rho - 1$ = {with_error(self.q6[r]['xz']['layering_peak'], self.q6[r]['xz']['layering_peak_err'])}",
                  lambda r: not layered(r),
                  'no 0.05 d bin of $\\rho(y)$ more than 20 % and 5 errors above the mean density')
        if self.tails:
            rows.append(self.tails.decay_claim())
        rows.append(self.stress_claim())
        rows.extend(self.experiment_claims())
        return markdown_table(['claim of the paper', 'this study, by $\\phi$', 'verdict', 'rule'], rows)

    # The paper's experimental findings (a gravity-driven flow of glass beads past a rough wall,
    # index-matched): judged from the experiment preset's channels when it is built
    # (experiment_report.py), else listed, untested.
    EXPERIMENT_CLAIMS = (
        'experiment: $\\psi_{ii}$ decays within about $1/\\dot\\gamma$, $\\psi_{yy}$ faster in the layers by the rough wall',
        'experiment: sheared $\\psi$ decays faster than the unsheared flow\'s, which turns negative',
        'experiment: the sheared decay is closer to an exponential than to $t^{-5/2}$, $t^{-7/2}$ or $t^{-15/4}$',
        'experiment: $q_6$ in the vorticity plane falls from 0.075 by the wall to below 0.03 a few $d$ away; '
        'about 0.1 in the shear plane',
        'experiment: layering by the side walls, and sub-diffusive motion across the gradient there',
    )

    def experiment_claims(self):
        if self.experiment:
            return self.experiment.claims(self.EXPERIMENT_CLAIMS)
        return [[text, 'no run of this study', 'untestable here: no scene of the experiment (a gravity-driven '
                 'flow past a rough wall) exists yet', 'the paper\'s Figs. 1, 2 and its text'] for text in self.EXPERIMENT_CLAIMS]

    def stress_claim(self):
        """No analytic shear-rate^(3/2) term in the stress: P_xy / shear_rate^2 of the methods preset's
        sheared ladder (phi = 0.5, e = 0.9) must not depend on N at the two largest N."""
        text = 'sheared: no $\\dot\\gamma^{3/2}$ term in the stress'
        if self.tails:
            return self.tails.stress_claim(text)
        rule = ('$P_{xy}/\\dot\\gamma^2$ of the sheared cost-error ladder, longest run at each $N$: the two largest '
                '$N$ agree within 2 errors (batch means of the thermo series); an $N$-dependent excess would be the '
                'correction')
        if not Methods.built(self.methods):
            return [text, 'the methods preset was not built', 'untestable here: no runs at several $N$', rule]
        tables = self.methods / 'tables'
        summary = {r['run']: r for r in Table(tables / 'summary.tsv').records()}
        parameters = run_parameters(self.methods)
        longest = {}
        for runs in ladder_groups(self.methods).values():
            for r in runs:
                s = summary.get(r)
                if s is None or s['shear_rate'] <= 0:
                    continue
                length = parameters[r]['production']
                if s['N'] not in longest or length > longest[s['N']][0]:
                    longest[s['N']] = (length, s['Pxy'] / s['shear_rate'] ** 2, s['Pxy_err'] / s['shear_rate'] ** 2)
        sizes = sorted(longest)
        shown = '; '.join(f'$N$ = {int(n)}: {with_error(longest[n][1], longest[n][2])}' for n in sizes)
        if len(sizes) < 2 or not all(math.isfinite(longest[n][2]) for n in sizes[-2:]):
            return [text, shown or 'no sheared ladder', 'untestable here: fewer than two sizes with errors', rule]
        (_, a, ea), (_, b, eb) = longest[sizes[-2]], longest[sizes[-1]]
        verdict = 'supported' if abs(a - b) < 2 * math.hypot(ea, eb) else f'differs: $N$ = {int(sizes[-1])} against {int(sizes[-2])}'
        return [text, shown, verdict, rule]


def fill(template, study):
    values = study.values()
    tables = {name[len('table_'):]: getattr(study, name) for name in dir(study) if name.startswith('table_')}
    methods = Methods(study.methods, study) if Methods.built(study.methods) else None
    not_built = ('*Not built: this report was made without the `methods` preset (`make all` builds it for the '
                 'paper preset; `make all PRESET=methods` alone).*')
    for name in ('starts', 'stability', 'cost_error', 'model'):
        tables['section:' + name] = getattr(methods, 'section_' + name) if methods else (lambda: not_built)
    tables['section:experiment'] = study.experiment.section if study.experiment else (
        lambda: '*Not built: this report was made without the `experiment` preset (`make all PRESET=experiment`, '
                'about 20 minutes, most of it one sheared channel on one core; then `make all` again shows it here).*')
    tables['section:tails'] = study.tails.section if study.tails else (
        lambda: '*Not built: this report was made without the `tails` preset (`make all PRESET=tails`, about an hour '
                'on two cores; then `make all` again shows it here).*')

    def replace(match):
        key = match.group(1).strip()
        if key.startswith('section:'):
            if key not in tables:
                raise SystemExit(f'report.py: the template asks for {key!r}, which is not a known section')
            return tables[key]()
        if key.startswith('table:'):
            name = key[len('table:'):]
            if name not in tables:
                raise SystemExit(f'report.py: the template asks for table {name!r}; known: {", ".join(sorted(tables))}')
            return tables[name]()
        if key not in values:
            raise SystemExit(f'report.py: the template asks for {key!r}, which no table provides; known: {", ".join(sorted(values))}')
        return values[key]

    return re.sub(r'\{\{([^}]+)\}\}', replace, template)


def main():
    arguments = argparse.ArgumentParser(description='Fills the report template with numbers from the tables.')
    for name in ('template', 'preset_dir', 'preset_name', 'output'):
        arguments.add_argument(name)
    arguments.add_argument('--shown', action='append', default=[],
                           help='the directory of a preset whose results the report shows: a methods preset '
                                '(its sections), a tails preset (the large-N section) or an experiment preset (its '
                                'section and claims); repeatable')
    a = arguments.parse_args()
    methods = next((d for d in a.shown if Methods.built(d)), None)
    tails = next((d for d in a.shown if Tails.built(d)), None)
    # The experiment's channels: a shown experiment preset, or this preset's own (CI's miniature).
    experiment = next((d for d in a.shown if Experiment.built(d)), a.preset_dir if Experiment.built(a.preset_dir) else None)
    for d in a.shown:
        if d not in (methods, tails, experiment):
            raise SystemExit(f'report.py: --shown {d}: neither a methods, a tails nor an experiment preset\'s results')
    text = fill(Path(a.template).read_text(), Study(a.preset_dir, a.preset_name, methods, tails, experiment))
    partial = Path(a.output + '.partial')
    partial.write_text(text)
    partial.replace(a.output)


if __name__ == '__main__':
    main()
