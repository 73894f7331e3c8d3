#!/usr/bin/python3
"""The methods preset's sections of the paper's report: the two starts, the stability map, cost
against error, and what a bigger model changes. Read by report.py when the methods results exist."""
import math
from pathlib import Path

from stability import VERDICTS
from tables import Table, ladder_groups, markdown_table, number, phi_text, run_parameters, with_error

# The report's table shows study/stability.py's verdicts in this order: the runs that went on first.
VERDICT_DISPLAY = ('steady', 'clustered', 'banded', 'ordered', 'collapse', 'overlap', 'failed')
assert sorted(VERDICT_DISPLAY) == sorted(VERDICTS), 'VERDICT_DISPLAY must order stability.py\'s verdicts'


def cost_error_rows(methods_dir):
    """cost_error.tsv as dicts (value columns as floats)."""
    return Table(Path(methods_dir) / 'tables' / 'cost_error.tsv').records()


def scaling(rows, quantity, n):
    """Slope of log(error) against log(cpu_s) over one N's production ladder (-1/2 for plain averaging)."""
    points = [(math.log(r['cpu_s']), math.log(r['error'])) for r in rows
              if r['quantity'] == quantity and r['N'] == n and r['error'] > 0 and math.isfinite(r['error'])]
    if len(points) < 2:
        return float('nan')
    mx = sum(p[0] for p in points) / len(points)
    my = sum(p[1] for p in points) / len(points)
    sxx = sum((p[0] - mx) ** 2 for p in points)
    return sum((p[0] - mx) * (p[1] - my) for p in points) / sxx if sxx > 0 else float('nan')


def longest_by_size(rows, quantity):
    """{N: the row of `quantity` from that N's longest run}: the ladders' arms reach different lengths."""
    out = {}
    for r in rows:
        if r['quantity'] == quantity and (int(r['N']) not in out or r['production'] > out[int(r['N'])]['production']):
            out[int(r['N'])] = r
    return out


def correlator_table(all_rows):
    """Multiple-tau against the exact correlator at equal length: value, error, distance, cost."""
    out = []
    for r in all_rows:
        if r['case'] != 'correlators-multitau':
            continue
        exact = next(x for x in all_rows if x['case'] == 'correlators-exact' and x['production'] == r['production']
                     and x['quantity'] == r['quantity'])
        out.append([r['quantity'].replace('_', ' '), number(r['production']), with_error(r['value'], r['error']),
                    with_error(exact['value'], exact['error']),
                    number(r['distance'] / math.hypot(r['error'], exact['error']), 2) if r['error'] > 0 else '--',
                    number(exact['cpu_s'] / r['cpu_s'], 2)])
    return markdown_table(['quantity', 'production', 'multiple-tau', 'exact', 'difference / error',
                           'exact costs (x)'], out)


class Methods:
    """The methods preset's results, shown in the paper's report (sections 'starts' and 'stability')."""

    @staticmethod
    def built(directory):
        """Whether the methods preset's results are all there (its last tables)."""
        return bool(directory) and all((Path(directory) / 'tables' / t).exists() for t in ('stability.tsv', 'cost_error.tsv'))

    def __init__(self, directory, study):
        """`study`: the report's own preset, whose protocol the sections compare the methods runs with."""
        first = study.parameters[study.runs[0]]
        self.study_n = first['N']
        # The production of one state point: its replicas pooled.
        self.study_production = first['production'] * len(study.members[study.runs[0]])
        fluid = [r for r in study.runs if r in study.fluid_only]
        self.fluid_n = study.parameters[fluid[0]]['N'] if fluid else None
        self.msd_reach = min((max(study.msd[r].column('shear_strain')) for r in study.sheared), default=float('nan'))
        self.dir = Path(directory)
        tables = self.dir / 'tables'
        self.summary = {r['run']: r for r in Table(tables / 'summary.tsv').records()}
        self.stability = Table(tables / 'stability.tsv').records()
        self.tails = {r: Table(tables / f'fit-tail-{r}.tsv') for r in self.summary if (tables / f'fit-tail-{r}.tsv').exists()}
        self.vacf = {r: Table(tables / f'vacf-{r}.tsv') for r in self.summary}
        # The runs' parameters, those of the stability map's completed runs beside (a run that failed has no run file).
        self.parameters = run_parameters(self.dir) | run_parameters(self.dir, 'stability-parameters.tsv')

    def protocol(self, run):
        """N and the run lengths of one run, as the captions state them."""
        c = self.parameters[run]
        return f"N = {c['N']}, {number(c['equilibration'])} + {number(c['production'])} collisions per particle"

    def figure(self, name):
        return f'../{self.dir.name}/figures/{name}.pdf'

    def section_starts(self):
        rows = []
        for r in sorted(self.summary):
            s = self.summary[r]
            v = self.vacf[r]
            psi, err, t = v.column('psi'), v.column('psi_err'), v.column('t')
            k_min = min(range(len(t)), key=lambda k: psi[k])
            tail = self.tails.get(r)
            rows.append([r, phi_text(s), number(s['Z']), number(s['Z_CS']), number(s['Q6']),
                         'yes' if s['crystallised'] == 1 else 'no', f'{with_error(psi[k_min], err[k_min])} at $t$ = {number(t[k_min])}',
                         with_error(tail.first('alpha'), tail.first('alpha_err')) if tail else '--'])
        table = markdown_table(['run', '$\\phi$', '$Z$', '$Z_{CS}$', '$Q_6$', 'crystal', 'most negative $\\psi$',
                                'tail $\\alpha$'], rows)
        phis = ' and '.join(sorted({phi_text(s) for s in self.summary.values()}))
        return (f'![$|\\psi(t)|$ of elastic spheres at $\\phi$ = {phis} from the paper\'s FCC start and from '
                f'random positions grown to $\\phi$ (Lubachevsky–Stillinger), {self.protocol(sorted(self.summary)[0])}, '
                f'drawn as Fig. 3a. What to see: whether the two starts give the same $\\psi$; the '
                f'structure column below says which runs were crystals.]({self.figure("starts")})\n\n' + table +
                '\n\n$Z$ far above Carnahan–Starling with $Q_6$ near zero is a compressed glassy packing that has not '
                'relaxed; $Q_6 > 0.2$ a crystal. The paper\'s Fig. 3a curves are those of whichever state its runs were in: '
                'it does not report their structure.')

    def section_stability(self):
        counts = {}
        for row in self.stability:
            key = ('TC' if row['tc_time'] > 0 else 'no TC', row['verdict'])
            counts[key] = counts.get(key, 0) + 1
        rows = []
        for tc in ('no TC', 'TC'):
            rows.append([tc] + [str(counts.get((tc, v), 0)) for v in VERDICT_DISPLAY])
        table = markdown_table(['model'] + list(VERDICT_DISPLAY), rows)
        worst = max((row['max_overlap'] for row in self.stability if math.isfinite(row['max_overlap'])), default=float('nan'))
        paper = [row for row in self.stability if abs(row['restitution'] - 0.9) < 1e-9 and row['packing_fraction'] <= 0.59 + 1e-9]
        paper_ok = all(row['verdict'] == 'steady' for row in paper)
        first = next((row['run'] for row in self.stability if row['run'] in self.parameters), None)  # they share the protocol
        if first is None:
            raise SystemExit(f'{self.dir}/tables/stability-parameters.tsv: no run of the stability map completed')
        tc = max(row['tc_time'] for row in self.stability)
        return (f'![Sheared runs ({self.protocol(first)}, $\\dot\\gamma$ = {number(self.parameters[first]["shear_rate"])}, '
                f'start {self.parameters[first]["start"]}) over restitution and packing fraction, without (left) and with (right) the TC model ($t_c$ = {number(tc)}). What to see: '
                f'where event-driven dynamics of inelastic spheres stops working (inelastic collapse) and what the TC '
                f'model buys.]({self.figure("stability")})\n\n' + table +
                f'\n\nLargest overlap in any completed run: {number(worst)} d. The paper\'s state points '
                f'($e$ = 0.9, $\\phi \\le 0.59$) are {"all steady, without and with TC" if paper_ok else "not all steady: see the map"}. '
                'Rules (study/stability.py): collapse and overlap are the engine\'s own errors; ordered means a final '
                '$Q_6 > 0.2$; clustered a sphere count over 10 slabs in $y$ spread more than three times a random one\'s; '
                'banded a mean $v_x$ over those slabs off the imposed $\\dot\\gamma (y - L/2)$ by more than three times '
                'thermal noise. '
                'Runs this short see only fast instabilities: clustering that grows over longer times, or in boxes '
                'larger than the instability length, is not excluded.')

    def section_cost_error(self):
        all_rows = cost_error_rows(self.dir)
        rows = [r for r in all_rows if not r['case'].startswith('correlators')]
        correlator_n = next((int(r['N']) for r in all_rows if r['case'].startswith('correlators')), '--')
        sizes = sorted({int(r['N']) for r in rows})
        longest = max(r['production'] for r in rows)
        study_longest = max((r['production'] for r in rows if r['N'] == self.study_n), default=float('nan'))
        table_rows = []
        for q in dict.fromkeys(r['quantity'] for r in rows):
            line = [q.replace('_', ' ')]
            by_size = longest_by_size(rows, q)
            for n in sizes:
                if n not in by_size:
                    line.append('--')
                    continue
                r = by_size[n]
                shown = with_error(r['value'], r['error']) if math.isfinite(r['error']) else number(r['value'])
                line.append(f"{shown} [{number(r['production'])}]" +
                            (f" (dist. {number(r['distance'], 2)})" if math.isfinite(r['distance']) else ''))
            line.append(number(scaling(rows, q, self.study_n), 2))
            table_rows.append(line)
        table = markdown_table(['quantity'] + [f'N = {n}' for n in sizes] + [f'error $\\propto$ cost$^{{x}}$, N = {self.study_n}'],
                               table_rows)
        return (f'![Statistical error (filled) and distance to the reference (open) of each quantity against the CPU '
                f'seconds of its run, over production lengths up to {number(longest)} collisions per particle and '
                f'N = {", ".join(str(n) for n in sizes)}. References: Carnahan–Starling for $Z$, otherwise the run '
                f'with the most collisions. What to see: errors fall as cost$^{{-1/2}}$ where averaging is all that '
                f'matters; a distance that stays above the error marks a bias (finite size, or too short an '
                f'equilibration).]({self.figure("cost_error")})\n\n'
                f'Values from the longest run of each system size (its production in square brackets; distance to the '
                f'reference in round ones), and the fitted scaling exponent of the error with cost at N = '
                f'{self.study_n}:\n\n' + table +
                f'\n\nThe two correlators at equal length (N = {correlator_n}; the exact one keeps every origin up to '
                'its last lag, the multiple-tau one block-averages its upper levels):\n\n' + correlator_table(all_rows) +
                f'\n\nThis report\'s state points (N = {self.study_n}, {number(self.study_production)} collisions per particle '
                'pooled over their seeds) '
                + self.study_on_ladder(study_longest))

    def study_on_ladder(self, study_longest):
        """Where the report's own runs sit on the ladder of their N."""
        ratio = self.study_production / study_longest
        if abs(ratio - 1.0) < 0.05:
            return (f'are as long as the longest N = {self.study_n} run here: their statistical errors are those of '
                    f'the N = {self.study_n} column.')
        return (f'cost about {number(ratio, 2)} times the longest run of the same N here, so their statistical '
                f'errors are about {number(math.sqrt(1.0 / ratio), 2)} times those in the N = {self.study_n} column.')


    def section_model(self):
        """For each figure: the model and sizes used, and the evidence that more would not change it."""
        rows = [r for r in cost_error_rows(self.dir) if not r['case'].startswith('correlators')]

        def finite_size(case_quantity):
            """The study's N against the largest, each from its longest run, in units of their joint error."""
            by_size = longest_by_size(rows, case_quantity)
            largest = max(by_size, default=None)
            if self.study_n not in by_size or largest is None or largest == self.study_n:
                return 'not measured'
            small, big = by_size[self.study_n], by_size[largest]
            difference = abs(small['value'] - big['value'])
            joint = math.hypot(small['error'], big['error'])
            sigma = difference / joint if joint > 0 else float('nan')
            return (f"{case_quantity}: N = {self.study_n} ({number(small['production'])} collisions per particle) "
                    f"differs from N = {largest} ({number(big['production'])}) by {number(difference, 2)}, "
                    f"{number(100 * difference / abs(big['value']), 2)} % of the value ({number(sigma, 2)} joint errors)")

        steady = [row for row in self.stability if abs(row['restitution'] - 0.9) < 1e-9 and row['packing_fraction'] <= 0.59 + 1e-9]
        tc_needed = any(row['verdict'] != 'steady' for row in steady if row['tc_time'] == 0)
        ladders = {run for runs in ladder_groups(self.dir).values() for run in runs}
        crystals = [r for r, s in sorted(self.summary.items()) if s['crystallised'] == 1 and r not in ladders]
        sheared_q = next((r['quantity'] for r in rows if r['case'] == 'sheared' and r['quantity'].startswith('psi')), None)
        elastic_q = next((r['quantity'] for r in rows if r['case'] == 'elastic' and r['quantity'].startswith('psi')), None)
        table = [
            ['3a (elastic $\\psi$)', (f'smooth elastic spheres, the metastable fluid: N = {self.fluid_n}, compressed '
                                      f'starts, blocks before crystallisation only; the paper\'s FCC protocol at '
                                      f'N = {self.study_n} beside it' if self.fluid_n else
                                      f'smooth elastic spheres, N = {self.study_n}, FCC start'),
             finite_size(elastic_q) + '; the tail past the sound crossing time of the box is cut off at any N this size'],
            ['3b, components (sheared $\\psi$)', f'smooth spheres, e = 0.9, Lees–Edwards, N = {self.study_n}, no TC',
             finite_size(sheared_q) + '; ' + ('TC needed at the paper\'s state points' if tc_needed else
                                              'the stability map finds the paper\'s state points steady without TC')],
            ['4 (MSD)', 'as 3b', f'the MSD tables reach $\\dot\\gamma t$ = {number(self.msd_reach, 2)}, the crossover to '
                                 'diffusion is near 1 (claims table: slopes past it)'],
            ['3a dense runs (start)', 'FCC as the paper; compressed start beside it',
             'crystalline at the end: ' + (', '.join(crystals) if crystals else 'none') +
             '; a bigger or longer run does not make the dense elastic state a fluid'],
            ['all', 'no rotation, gravity or interstitial fluid',
             'the paper\'s simulations use none of them; the experiment\'s panels that would need them are not reproduced'],
        ]
        return markdown_table(['figure', 'model and size used', 'what a bigger or longer model changes (measured)'], table)
