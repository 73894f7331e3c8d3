#!/usr/bin/python3
"""Cost against error over a preset's ladders of system size and production length.

    cost_error.py PRESET_DIR   -> PRESET_DIR/tables/cost_error.tsv (one row per run and quantity)

The ladders are the sweeps a preset marks `ladder = "<group>"`; edpreset lists their runs in
PRESET_DIR/ladders.tsv. A ladder is of one of three kinds, read off its runs' parameters (tables/parameters.tsv): elastic (at rest),
sheared, or a correlator comparison (its runs differ in correlator). For each quantity a
figure of the paper rests on: its value, its statistical error (the jackknife error of the tables,
where the table has one) and its distance to a reference: Carnahan-Starling for Z, otherwise the
ladder's run with the most collisions (N x production; the larger N on a tie), whose own distance is
left out. In a correlator comparison the reference is the exact run of equal length. The cost is the
run's wall-clock seconds on one core (from timing.tsv), so this table is not reproducible byte for
byte and is not hashed.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from tables import Table, ladder_groups, run_parameters  # noqa: E402

# (ladder, quantity, how to read it from a run's tables) - lags in the table's own time column
LAGS = {'elastic': ('t', [0.1, 0.5]), 'sheared': ('shear_strain', [0.05, 0.1]),
        'correlators': ('shear_strain', [0.05, 0.1, 0.3])}


def at_lag(vacf, column, x):
    """psi and its error at the tabulated lag nearest to x."""
    xs = vacf.column(column)
    k = min(range(len(xs)), key=lambda i: abs(xs[i] - x))
    return vacf.column('psi')[k], vacf.column('psi_err')[k]


def quantities(case, run, tables, summary):
    out = []
    vacf = Table(tables / f'vacf-{run}.tsv')
    column, lags = LAGS[case]
    for x in lags:
        value, error = at_lag(vacf, column, x)
        out.append((f'psi({column}={x:g})', value, error))
    s = summary[run]
    if case == 'elastic':
        out.append(('Z', s['Z'], float('nan')))
        out.append(('D', s['D'], float('nan')))
    elif case == 'correlators':
        fit = Table(tables / f'fit-exp-{run}.tsv')
        out.append(('tau', fit.first('tau'), fit.first('tau_err')))
    else:
        fit = Table(tables / f'fit-exp-{run}.tsv')
        out.append(('tau', fit.first('tau'), fit.first('tau_err')))
        out.append(('T_over_shear2', s['T_over_shear2'], float('nan')))
    return out


def kind_of(parameters):
    """elastic, sheared or correlators: what a ladder measures, from its runs' parameters."""
    if len({p['correlator'] for p in parameters.values()}) > 1:
        return 'correlators'
    sheared = {p['shear_rate'] > 0 for p in parameters.values()}
    if len(sheared) > 1:
        raise SystemExit('cost_error.py: a ladder mixes sheared and elastic runs: ' + ', '.join(sorted(parameters)))
    return 'sheared' if sheared.pop() else 'elastic'


def main():
    directory = Path(sys.argv[1])
    tables = directory / 'tables'
    summary = {r['run']: r for r in Table(tables / 'summary.tsv').records()}
    timing = {r['run']: r for r in Table(tables / 'timing.tsv').records()}
    every = run_parameters(directory)
    rows = []
    for group, runs in ladder_groups(directory).items():
        parameters = {r: every[r] for r in runs}
        case = kind_of(parameters)
        size = {r: (parameters[r]['N'], parameters[r]['production']) for r in runs}
        for r in runs:
            # The reference: the run with the most collisions; for the correlator pair, the exact one of equal length.
            if case == 'correlators':
                reference = next(x for x in runs if size[x] == size[r] and parameters[x]['correlator'] == 'exact')
            else:
                reference = max(runs, key=lambda x: (size[x][0] * size[x][1], size[x][0]))
            ref_values = {q: v for q, v, _ in quantities(case, reference, tables, summary)}
            for q, value, error in quantities(case, r, tables, summary):
                if q == 'Z':
                    distance, against = abs(value - summary[r]['Z_CS']), 'Carnahan-Starling'
                elif r == reference:
                    distance, against = float('nan'), 'reference'
                else:
                    distance, against = abs(value - ref_values[q]), reference
                rows.append([r, case if case != 'correlators' else 'correlators-' + parameters[r]['correlator'],
                             size[r][0], size[r][1], timing[r]['wall_s'], q, value, error, distance, against])
    lines = ['# study/cost_error.py ' + str(directory),
             '# one row per run and quantity: value, statistical error (jackknife over blocks; nan where the table '
             'has none), distance to the reference named in the last column',
             '# cpu_s: wall-clock seconds of the run on one core (timing.tsv): not reproducible, not hashed',
             '# columns: run case N[1] production[1] cpu_s[s] quantity value error distance reference',
             '\t'.join(['run', 'case', 'N', 'production', 'cpu_s', 'quantity', 'value', 'error', 'distance', 'reference'])]
    for r in rows:
        lines.append('\t'.join(str(c) if isinstance(c, (str, int)) else repr(float(c)) for c in r))
    out = tables / 'cost_error.tsv'
    partial = out.with_suffix('.tsv.partial')
    partial.write_text('\n'.join(lines) + '\n')
    partial.replace(out)


if __name__ == '__main__':
    main()
