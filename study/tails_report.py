#!/usr/bin/python3
"""The tails preset's results (study/tails.py's tables), shown in the paper's report: the section
"Does the fast decay survive large N?", the claim it judges and P_xy / shear_rate^2 against N."""
import math
from pathlib import Path

from tables import Table, make_list, markdown_table, number, run_parameters, set_members, with_error
from tails import AGREE_SIGMAS, ALPHA_TOLERANCE, AMPLITUDE_TOLERANCE, BELOW_SIGMAS, sigmas


class Tails:
    """One built tails preset (tails, or the larger tails-cluster)."""

    @staticmethod
    def built(directory):
        return bool(directory) and (Path(directory) / 'tables' / 'tails-verdict.tsv').exists()

    def __init__(self, directory):
        self.dir = Path(directory)
        tables = self.dir / 'tables'
        self.sheared = Table(tables / 'tails.tsv').records()
        self.verdicts = Table(tables / 'tails-verdict.tsv').records()
        self.elastic = Table(tables / 'tails-elastic.tsv').records()
        self.members = set_members(self.dir)
        timing = {r['run']: r for r in Table(tables / 'timing.tsv').records()}
        self.cpu_seconds = sum(timing[r]['wall_s'] for runs in self.members.values() for r in runs)
        every = run_parameters(self.dir)
        self.parameters = {s: every[runs[0]] for s, runs in self.members.items()}
        self.collisions = sum((c['equilibration'] + c['production']) * c['N'] * len(self.members[s])
                              for s, c in self.parameters.items())

    def figure(self, name):
        return f'../{self.dir.name}/figures/{name}.pdf'

    def figure_phi(self, name):
        """The packing fraction of a figure's sets, as its caption names it."""
        sets = make_list(self.dir, 'PRESET_FIGURE_' + name)
        phis = sorted({f"{r['phi']:.2f}" for r in self.sheared + self.elastic if r['set'] in sets})
        return ', '.join(phis)

    def figures(self, prefix):
        """The preset's figures whose names begin with `prefix` (its [figures], not what lies on disk)."""
        return sorted(f for f in make_list(self.dir, 'PRESET_FIGURES') if f.startswith(prefix))

    def length(self, s):
        c = self.parameters[s]
        return f"{len(self.members[s])} x ({number(c['equilibration'])} + {number(c['production'])})"

    def ratio_table(self):
        rows = [[f"{r['phi']:.2f}", str(int(r['N'])), self.length(r['set']), with_error(r['psi_1'], r['psi_1_err']),
                 with_error(r['psi_3'], r['psi_3_err']), with_error(r['ratio'], r['ratio_err']),
                 f"{number(r['ratio_lo'])} .. {number(r['ratio_hi'])}", with_error(r['alpha_1_3'], r['alpha_1_3_err']),
                 number(r['t_nu'], 2), number(r['L_over_c'], 2)]
                for r in sorted(self.sheared, key=lambda r: (r['phi'], r['N']))]
        return markdown_table(['$\\phi$', '$N$', 'seeds x (equil. + prod.)', '$\\psi(\\dot\\gamma t = 1)$',
                               '$\\psi(3)$', '$R$', '95 %', '$\\alpha_{1,3}$', '$t_\\nu$', '$L/c$'], rows)

    def verdict_table(self):
        rows = [[f"{v['phi']:.2f}", str(int(v['N'])), with_error(v['ratio'], v['ratio_err']), number(v['sigmas_below_1'], 2),
                 '--' if math.isnan(v['N_next']) else str(int(v['N_next'])),
                 '--' if math.isnan(v['N_next']) else with_error(v['ratio_next'], v['ratio_next_err']),
                 number(v['sigmas_apart'], 2), v['verdict'].replace('t^-3/2', '$t^{-3/2}$')] for v in self.verdicts]
        return markdown_table(['$\\phi$', 'largest $N$', '$R$', '$\\sigma$ below 1', 'next $N$', 'its $R$',
                               '$\\sigma$ apart', 'verdict'], rows)

    def elastic_table(self):
        rows = [[str(int(r['N'])), self.length(r['set']), f"{number(r['window_from'])} .. {number(r['window_to'])}",
                 f"{number(r['rule_from'])} .. {number(r['rule_to'])}", with_error(r['alpha'], r['alpha_err']),
                 f"{number(r['alpha_lo'])} .. {number(r['alpha_hi'])}", number(r['alpha_syst'], 2),
                 with_error(r['amplitude_ratio'], r['amplitude_ratio_err']), 'yes' if r['passes'] == 1 else 'no']
                for r in sorted(self.elastic, key=lambda r: r['N'])]
        return markdown_table(['$N$', 'seeds x (equil. + prod.)', 'window ($\\tau$)', 'rule\'s window', '$\\alpha$',
                               '95 %', 'window syst.', '$\\psi / \\psi_{MC}$', 'passes'], rows)

    def stress_table(self):
        rows = [[f"{r['phi']:.2f}", str(int(r['N'])), with_error(r['Pxy_over_shear2'], r['Pxy_over_shear2_err']),
                 number(r['T_over_shear2'])] for r in sorted(self.sheared, key=lambda r: (r['phi'], r['N']))]
        return markdown_table(['$\\phi$', '$N$', '$P_{xy}/\\dot\\gamma^2$', '$T/\\dot\\gamma^2$'], rows)

    def by_phi(self, phi):
        return sorted((r for r in self.sheared if abs(r['phi'] - phi) < 1e-9), key=lambda r: r['N'])

    def box_statement(self):
        """Plainly: is the N = 500 decay (the paper's) a box effect? Compared at each phi between the
        smallest and the largest N: their R more than 2 combined errors apart."""
        lines = []
        for v in self.verdicts:
            rows = self.by_phi(v['phi'])
            small, large = rows[0], rows[-1]
            if small is large:
                continue
            apart = sigmas(large['ratio'] - small['ratio'], math.hypot(small['ratio_err'], large['ratio_err']))
            decay = (f"$R$ = {with_error(small['ratio'], small['ratio_err'])} at $N$ = {int(small['N'])} and "
                     f"{with_error(large['ratio'], large['ratio_err'])} at $N$ = {int(large['N'])} ({number(apart, 2)} "
                     f"errors apart)")
            if apart > 2:
                what = (f'the $N$ = {int(small["N"])} decay is faster than the large box\'s: part of it is the box')
                if sigmas(large['ratio'] - 1, large['ratio_err']) >= 3:
                    what += (f'; at $N$ = {int(large["N"])} $\\psi$ decays slower than $t^{{-3/2}}$ between strains 1 '
                             f'and 3 ($\\alpha_{{1,3}}$ = {with_error(large["alpha_1_3"], large["alpha_1_3_err"])})')
            elif apart < -2:
                what = f'the large box decays faster than $N$ = {int(small["N"])}'
            else:
                what = f'no size effect between $N$ = {int(small["N"])} and {int(large["N"])} at this precision'
            lines.append(f"- $\\phi$ = {v['phi']:.2f}: {decay}; {what}; verdict: {v['verdict'].replace('t^-3/2', '$t^{-3/2}$')}.")
        return '\n'.join(lines)

    def section(self):
        psi_figures = self.figures('tails_psi_')
        seeds = ' or '.join(sorted({str(len(m)) for m in self.members.values()}))
        blocks = ' or '.join(sorted({str(c['blocks']) for c in self.parameters.values()}))
        parts = [
            f'The `{self.dir.name}` preset: {len(self.sheared)} sheared state points ($e$ = 0.9, $\\dot\\gamma$ = 1) '
            f'and {len(self.elastic)} elastic ones at rest, each {seeds} seeds from a compressed fluid, '
            f'{number(self.collisions)} collisions in all; the runs took {number(self.cpu_seconds / 3600, 2)} CPU hours '
            '(the sum of their wall times; `timing.tsv`). Errors are delete-one-block jackknife errors over the '
            f'pooled blocks ({seeds} seeds x {blocks} blocks), intervals Student $t$.',
            'The test: $R = \\psi(\\dot\\gamma t = 3) / [\\psi(1)\\,3^{-3/2}]$, $\\psi$ at strain 3 over its '
            '$t^{-3/2}$ continuation from strain 1 ($R < 1$: faster than $t^{-3/2}$; '
            '$\\alpha_{1,3} = 3/2 - \\ln R / \\ln 3$, the mean exponent in between). The verdict rule: '
            f'"faster than $t^{{-3/2}}$ in the large-$N$ limit" if, at the largest $N$, $R$ lies at least {BELOW_SIGMAS} '
            f'errors below 1 and the two largest $N$ agree within {AGREE_SIGMAS} combined errors; "not decided: the box '
            'still matters" otherwise.',
        ]
        for name in psi_figures:
            parts.append(f'![Tails at $\\phi$ = {self.figure_phi(name)}. $\\psi$ against the strain for every $N$ (bands: one error), the $t^{{-3/2}}$ continuation '
                         f'from strain 1 of the largest $N$ (dashed), and right the local exponent. Ticks: $t_\\nu = '
                         f'L^2/(4\\pi^2(\\nu + D))$ (bottom; the slowest transverse box mode, $\\nu = -P_{{xy}}/'
                         f'(\\dot\\gamma\\rho)$ measured) and $L/c$ (top). What to see: whether the tail moves with '
                         f'$N$, and where it ends against the box times.]({self.figure(name)})')
        parts.append(self.ratio_table())
        parts.append(self.verdict_table())
        parts.append('What the data say about the paper\'s $N$ = 500:\n\n' + self.box_statement())
        for name in self.figures('tails_components_'):
            parts.append(f'![Components at $\\phi$ = {self.figure_phi(name)}. $\\psi_{{xx}}$ (flow), $\\psi_{{yy}}$ (gradient) and $\\psi_{{zz}}$ (vorticity) for every '
                         f'$N$. What to see: the theories give the flow plane and the vorticity direction different '
                         f'exponents (Kumaran: $t^{{-15/4}}$ and $t^{{-7/2}}$).]({self.figure(name)})')
        parts.append('**The elastic baseline** ($\\phi$ = 0.20 at rest). $\\alpha$ of $|\\psi| \\propto t^{-\\alpha}$ '
                     'on the preset\'s window, beside the rule\'s window [15 mean free times, min($L/c$, $t_\\nu$)] '
                     'recomputed from the measured mean free time and $D$; the amplitude as the least-squares factor '
                     'on the mode-coupling tail $\\psi_{MC} = (2/(3n))[4\\pi(D + \\nu)t]^{-3/2}$ ($D$ measured, $\\nu$ '
                     f'Enskog\'s). Pass: $|\\alpha - 3/2| \\le {ALPHA_TOLERANCE:.2f}$ and the amplitude within '
                     f'{AMPLITUDE_TOLERANCE * 100:.0f} %.')
        for name in self.figures('tails_elastic'):
            parts.append(f'![Elastic baseline. $\\psi$ of elastic spheres at rest, $\\phi$ = {self.figure_phi(name)}, for every $N$, with the mode-coupling '
                         f'tail (dashed) and the fit windows (ticks). What to see: a $t^{{-3/2}}$ stretch at the '
                         f'mode-coupling amplitude, ended by the box.]({self.figure(name)})')
        parts.append(self.elastic_table())
        parts.append('**The stress against $N$.** An analytic $\\dot\\gamma^{3/2}$ correction to the stress would show '
                     'as an $N$-dependent excess of $P_{xy}/\\dot\\gamma^2$ (errors: the spread of the seeds).')
        parts.append(self.stress_table())
        return '\n\n'.join(parts)

    def decay_claim(self):
        """The claims table's row: sheared psi decays faster than t^-3/2, in the large-N limit."""
        shown = '; '.join(f"{v['phi']:.2f}, $N$ = {int(v['N'])}: $R$ = {with_error(v['ratio'], v['ratio_err'])}"
                          for v in self.verdicts)
        decided = [v for v in self.verdicts if v['verdict'].startswith('faster')]
        if len(decided) == len(self.verdicts):
            verdict = 'supported at every $\\phi$'
        elif decided:
            verdict = ('supported at $\\phi$ = ' + ', '.join(f"{v['phi']:.2f}" for v in decided) +
                       '; not decided at the others')
        else:
            verdict = 'not decided: the box still matters'
        return ['sheared: $\\psi$ decays faster than $t^{-3/2}$ as $N$ grows', shown, verdict,
                f'the tails rule (section "Does the fast decay survive large $N$?", preset `{self.dir.name}`)']

    def stress_claim(self, text):
        """P_xy / shear_rate^2 at phi = 0.50 (else the first sheared phi): the two largest N agree within 2 errors."""
        if not self.sheared:
            return [text, 'no sheared set in the tails preset', 'untestable here', 'the tails preset']
        rows = self.by_phi(0.5) or self.by_phi(self.sheared[0]['phi'])
        seeds = ' or '.join(sorted({str(int(r['replicas'])) for r in rows}))
        rule = (f"$P_{{xy}}/\\dot\\gamma^2$ of the tails preset at $\\phi$ = {rows[0]['phi']:.2f}: the two largest $N$ "
                f"agree within 2 errors (the spread of {seeds} seeds); an $N$-dependent excess would be the correction")
        shown = '; '.join(f"$N$ = {int(r['N'])}: {with_error(r['Pxy_over_shear2'], r['Pxy_over_shear2_err'])}" for r in rows)
        if len(rows) < 2 or not all(math.isfinite(r['Pxy_over_shear2_err']) for r in rows[-2:]):
            return [text, shown, 'untestable here: fewer than two sizes with errors', rule]
        a, b = rows[-2], rows[-1]
        same = abs(a['Pxy_over_shear2'] - b['Pxy_over_shear2']) < 2 * math.hypot(a['Pxy_over_shear2_err'], b['Pxy_over_shear2_err'])
        return [text, shown, 'supported' if same else f"differs: $N$ = {int(b['N'])} against {int(a['N'])}", rule]
