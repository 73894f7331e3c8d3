#!/usr/bin/python3
"""Fills the report template (study/report.md) with numbers from a preset's tables.

    report.py TEMPLATE PRESET_DIR PRESET_NAME OUTPUT.md

The template's `{{key}}` placeholders are replaced by values computed here from the tables in
PRESET_DIR/tables and the configs in PRESET_DIR/configs; `{{table:name}}` by a Markdown table.
A placeholder this script cannot fill is an error: no number in the report is typed by hand.
The claims of the paper are judged here, each with the rule used stated beside the verdict.
"""
import math
import re
import sys
import tomllib
from pathlib import Path


class Table:
    """An edstat table: '#' notes, a '# columns:' line, then tab-separated rows."""

    def __init__(self, path):
        self.path = Path(path)
        self.notes, self.rows = [], []
        for line in self.path.read_text().splitlines():
            if line.startswith('# columns:'):
                # names with optional [unit]; a unit may hold spaces, as in Pxx[m/(d tau^2)]
                self.names = re.findall(r'([^\s\[]+)(?:\[[^\]]*\])?', line[len('# columns:'):])
            elif line.startswith('#'):
                self.notes.append(line[2:])
            elif line.strip():
                self.rows.append([self.parse(v) for v in line.split('\t')])

    @staticmethod
    def parse(text):
        try:
            return float(text)
        except ValueError:
            return text

    def column(self, name):
        k = self.names.index(name)
        return [row[k] for row in self.rows]

    def first(self, name):
        return self.rows[0][self.names.index(name)]

    def records(self):
        return [dict(zip(self.names, row)) for row in self.rows]


def number(x, digits=3):
    """A number as the report prints it: significant digits, TeX-safe."""
    if isinstance(x, str):
        return x
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return '--'
    if x != 0 and (abs(x) >= 1e5 or abs(x) < 1e-3):
        mantissa, exponent = f'{x:.{digits - 1}e}'.split('e')
        return f'${mantissa}\\times 10^{{{int(exponent)}}}$'
    return f'{x:.{digits}g}'


def with_error(value, error):
    """value +- error, the value rounded to the error's second significant digit."""
    if error is None or not math.isfinite(error) or error <= 0:
        return number(value)
    decimals = max(0, 1 - int(math.floor(math.log10(error))))
    return f'${value:.{decimals}f} \\pm {error:.{decimals}f}$'


def markdown_table(header, rows):
    lines = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    lines += ['| ' + ' | '.join(str(c) for c in row) + ' |' for row in rows]
    return '\n'.join(lines)


def phi_text(run):
    return f"{run['phi']:.2f}"


class Study:
    def __init__(self, directory, preset):
        self.dir = Path(directory)
        self.preset = preset
        tables = self.dir / 'tables'
        self.summary = {r['run']: r for r in Table(tables / 'summary.tsv').records()}
        self.timing = {r['run']: r for r in Table(tables / 'timing.tsv').records()}
        self.runs = sorted(self.summary, key=lambda r: (self.summary[r]['shear_rate'] > 0, self.summary[r]['phi']))
        self.sheared = [r for r in self.runs if self.summary[r]['shear_rate'] > 0]
        self.elastic = [r for r in self.runs if r not in self.sheared]
        self.vacf = {r: Table(tables / f'vacf-{r}.tsv') for r in self.runs}
        self.msd = {r: Table(tables / f'msd-{r}.tsv') for r in self.runs}
        self.q6 = {r: {row['plane']: row for row in Table(tables / f'q6-{r}.tsv').records()} for r in self.runs}
        self.fit_exp = {r: Table(tables / f'fit-exp-{r}.tsv') for r in self.sheared}
        self.fit_power = {r: Table(tables / f'fit-power-{r}.tsv') for r in self.sheared}
        self.fit_tail = {r: Table(tables / f'fit-tail-{r}.tsv') for r in self.elastic}
        self.configs = {r: tomllib.loads((self.dir / 'configs' / f'{r}.toml').read_text()) for r in self.runs}

    # ---- measurements used by the claims

    def negative_region(self, run, sigmas=3.0):
        """The first lag where psi stands `sigmas` errors below zero, and the most negative psi."""
        v = self.vacf[run]
        t, psi, err = v.column('t'), v.column('psi'), v.column('psi_err')
        first = next((t[k] for k in range(len(t)) if psi[k] < -sigmas * err[k]), None)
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
        v = {'preset': self.preset, 'runs': str(len(self.runs))}
        wall = sum(self.timing[r]['wall_s'] for r in self.runs)
        v['cpu_minutes'] = number(wall / 60)
        collisions = sum((self.configs[r]['run']['production'] + self.configs[r]['run']['equilibration'])
                         * self.configs[r]['system']['particles'] for r in self.runs)
        v['total_collisions'] = number(collisions)
        v['mean_speed'] = number(collisions / wall)
        first = self.configs[self.runs[0]]
        v['N'] = str(first['system']['particles'])
        v['equilibration'] = number(first['run']['equilibration'])
        v['production'] = number(first['run']['production'])
        v['blocks'] = str(first['run']['blocks'])
        v['interval'] = number(first['sample']['interval'])
        crystals = [r for r in self.runs if self.summary[r]['crystallised'] == 1]
        v['crystallised_runs'] = ', '.join(crystals) if crystals else 'none'
        return v

    # ---- the tables the template places

    def table_runs(self):
        rows = []
        for r in self.runs:
            s, c, t = self.summary[r], self.configs[r], self.timing[r]
            rows.append([r, phi_text(s), number(s['restitution']), number(s['shear_rate']), int(s['N']), int(s['seed']),
                         number(c['run']['equilibration']), number(c['run']['production']),
                         number(c['sample']['interval']), number(t['wall_s']), number(t['collisions_per_s'])])
        return markdown_table(['run', '$\\phi$', '$e$', '$\\dot\\gamma$', 'N', 'seed', 'equil.', 'prod.',
                               'sample $\\Delta t$', 'wall s', 'coll./s'], rows)

    def table_summary(self):
        rows = []
        for r in self.runs:
            s = self.summary[r]
            rows.append([r, number(s['T']), number(s['T_over_shear2']), number(s['Z']), number(s['Z_CS']),
                         number(s['Pxy']), number(s['collision_rate']), number(s['D']), number(s['Q6']),
                         'yes' if s['crystallised'] == 1 else 'no', int(s['overlaps'])])
        return markdown_table(['run', '$T$', '$T/\\dot\\gamma^2$', '$Z$', '$Z_{CS}$', '$P_{xy}$', 'coll. rate',
                               '$D$', '$Q_6$', 'crystal', 'overlaps'], rows)

    def table_fits(self):
        rows = []
        for r in self.sheared:
            e, p = self.fit_exp[r], self.fit_power[r]
            rows.append([r, with_error(e.first('tau'), e.first('tau_err')), number(e.first('chi2_per_dof')),
                         with_error(p.first('alpha'), p.first('alpha_err')), number(p.first('chi2_per_dof')),
                         f"{number(e.first('t_min'))} .. {number(e.first('t_max'))}",
                         'exp' if e.first('aic') < p.first('aic') else 'power'])
        return markdown_table(['run', '$\\tau$ (strain)', '$\\chi^2$/dof', '$\\alpha$', '$\\chi^2$/dof',
                               'window ($\\dot\\gamma t$)', 'lower AIC'], rows)

    def table_tails(self):
        rows = []
        for r in self.elastic:
            f = self.fit_tail[r]
            alpha, err = f.first('alpha'), f.first('alpha_err')
            rows.append([r, with_error(alpha, err), number((alpha - 1.5) / err, 2), number(f.first('chi2_per_dof')),
                         f"{number(f.first('t_min'))} .. {number(f.first('t_max'))}"])
        return markdown_table(['run', '$\\alpha$ of $|\\psi| \\propto t^{-\\alpha}$', '$(\\alpha - 3/2)/\\sigma$',
                               '$\\chi^2$/dof', 'window ($t/\\tau$)'], rows)

    def table_q6(self):
        rows = []
        for r in self.runs:
            q = self.q6[r]
            rows.append([r] + [x for plane in ('xz', 'xy') for x in
                               (with_error(q[plane]['q6'], q[plane]['q6_err']), number(q[plane]['noise_floor']))]
                        + [number(self.summary[r]['Q6'])])
        return markdown_table(['run', '$q_6$ x-z (vorticity)', 'noise floor', '$q_6$ x-y (shear)', 'noise floor',
                               'global $Q_6$'], rows)

    def table_claims(self):
        rows = []

        def claim(text, measured, verdict, rule):
            rows.append([text, measured, verdict, rule])

        # Elastic psi: positive at phi = 0.2, negative (cage) at phi >= 0.4, reversal earlier at higher phi.
        for r in self.elastic:
            first, low, low_err, t_low = self.negative_region(r)
            phi = self.summary[r]['phi']
            expect_negative = phi >= 0.4 - 1e-9
            measured = (f'first $\\psi < -3\\sigma$ at $t = {number(first)}$; min $\\psi = {number(low)}$ '
                        f'at $t = {number(t_low)}$' if first is not None else f'no lag below $-3\\sigma$; min $\\psi = {number(low)}$')
            ok = (first is not None) == expect_negative
            claim(f"elastic $\\phi = {phi_text(self.summary[r])}$: $\\psi$ {'turns negative' if expect_negative else 'stays positive'}",
                  measured, 'matches' if ok else 'differs', 'a lag with $\\psi < -3\\sigma$')
        dense = [r for r in self.elastic if self.summary[r]['phi'] >= 0.4 - 1e-9]
        if len(dense) > 1:
            times = [self.negative_region(r)[3] for r in dense]
            decreasing = all(b <= a for a, b in zip(times, times[1:]))
            claim('elastic: the negative peak moves to shorter times as $\\phi$ grows',
                  ', '.join(f'{phi_text(self.summary[r])}: {number(t)}' for r, t in zip(dense, times)),
                  'matches' if decreasing else 'differs', 'time of the most negative $\\psi$')
        for r in self.elastic:
            f = self.fit_tail[r]
            alpha, err = f.first('alpha'), f.first('alpha_err')
            claim(f"elastic $\\phi = {phi_text(self.summary[r])}$: $|\\psi| \\propto t^{{-3/2}}$ at long times",
                  f'$\\alpha$ = {with_error(alpha, err)}', 'matches' if abs(alpha - 1.5) < 2 * err else 'differs',
                  '$|\\alpha - 3/2| < 2\\sigma$ on the tail window')
        # Sheared psi: no negative region, fast decay.
        for r in self.sheared:
            first, low, low_err, _ = self.negative_region(r)
            claim(f"sheared $\\phi = {phi_text(self.summary[r])}$: $\\psi$ shows no negative region",
                  f'min $\\psi$ = {with_error(low, low_err)}' + ('' if first is None else f', below $-3\\sigma$ from $\\dot\\gamma t = {number(first)}$'),
                  'matches' if first is None else 'differs', 'no lag with $\\psi < -3\\sigma$')
        for r in self.sheared:
            p = self.fit_power[r]
            alpha, err = p.first('alpha'), p.first('alpha_err')
            claim(f"sheared $\\phi = {phi_text(self.summary[r])}$: $\\psi$ decays faster than $t^{{-3/2}}$",
                  f'power fit $\\alpha$ = {with_error(alpha, err)}, exp. $\\tau$ = {with_error(self.fit_exp[r].first("tau"), self.fit_exp[r].first("tau_err"))}',
                  'matches' if alpha - 1.5 > 2 * err else 'differs', '$\\alpha > 3/2 + 2\\sigma$')
        # psi components nearly equal under shear.
        for r in self.sheared:
            strains = {c: self.decay_strain(r, f'psi_{c}') for c in ('xx', 'yy', 'zz')}
            spread = (max(strains.values()) - min(strains.values())) / (sum(strains.values()) / 3)
            claim(f"sheared $\\phi = {phi_text(self.summary[r])}$: $\\psi_{{xx}} \\approx \\psi_{{yy}} \\approx \\psi_{{zz}}$",
                  '1/e strains ' + ', '.join(f'{c}: {number(s)}' for c, s in strains.items()),
                  'matches' if spread < 0.2 else 'differs', '1/e strains within 20 % of their mean')
        # MSD slope -> 1 beyond unit strain.
        for r in self.sheared:
            slopes = self.msd_slopes(r)
            if any(s is None for s in slopes.values()):
                claim(f"sheared $\\phi = {phi_text(self.summary[r])}$: MSD slope $\\to 1$ for $\\dot\\gamma t > 1$",
                      'no lag past unit strain with a 10 % error', 'not measured', 'run too short')
                continue
            ok = all(abs(s[0] - 1) < 0.1 for s in slopes.values())
            claim(f"sheared $\\phi = {phi_text(self.summary[r])}$: MSD slope $\\to 1$ for $\\dot\\gamma t > 1$",
                  ', '.join(f'{a}: {number(s[0])}' for a, s in slopes.items()),
                  'matches' if ok else 'differs', 'mean local slope for $\\dot\\gamma t \\ge 1$ within 0.1 of 1')
        # q6 below 0.03 in both planes.
        for r in self.sheared:
            q = self.q6[r]
            values = {p: q[p]['q6'] for p in ('xz', 'xy')}
            floors = {p: q[p]['noise_floor'] for p in ('xz', 'xy')}
            below = all(values[p] < 0.03 for p in values)
            at_floor = all(values[p] < 1.5 * floors[p] for p in values)
            verdict = 'matches' if below else ('no order beyond noise' if at_floor else 'differs')
            claim(f"sheared $\\phi = {phi_text(self.summary[r])}$: $q_6 < 0.03$ (vorticity and shear planes)",
                  ', '.join(f'{p}: {number(values[p])} (floor {number(floors[p])})' for p in values),
                  verdict, '$q_6 < 0.03$; else $q_6 < 1.5\\times$ the random noise floor')
        return markdown_table(['claim of the paper', 'this study', 'verdict', 'rule'], rows)


def fill(template, study):
    values = study.values()
    tables = {name[len('table_'):]: getattr(study, name) for name in dir(study) if name.startswith('table_')}

    def replace(match):
        key = match.group(1).strip()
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
    if len(sys.argv) != 5:
        raise SystemExit('usage: report.py TEMPLATE PRESET_DIR PRESET_NAME OUTPUT')
    template = Path(sys.argv[1]).read_text()
    text = fill(template, Study(sys.argv[2], sys.argv[3]))
    partial = Path(sys.argv[4] + '.partial')
    partial.write_text(text)
    partial.replace(sys.argv[4])


if __name__ == '__main__':
    main()
