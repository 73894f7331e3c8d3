#!/usr/bin/python3
"""The stability map: each outcome run's verdict, from its outcome file and the summary table.

    stability.py PRESET_DIR RUN...   -> PRESET_DIR/tables/stability.tsv

Verdicts, in this order of precedence:
  collapse   the engine stopped with its inelastic-collapse error (repeated collisions in a
             vanishing time, engine/README.md);
  overlap    the engine stopped because an overlap passed [run] overlap_tolerance;
  failed     any other failure (the message is in the outcome file);
  ordered    completed, but the final global Q6 exceeds 0.2 (a crystal; FCC 0.575);
  clustered  completed, but the sphere count across 10 slabs in y varies more than three times
             as much as for a uniform random arrangement (density bands of the clustering instability);
  banded     completed, but the mean v_x over 10 slabs in y departs from the imposed profile
             shear_rate (y - L/2) by more than three times what thermal noise gives (shear banding,
             a plug);
  steady     completed, uniform and disordered, with the imposed velocity profile.
"""
import math
import re
import sys
import tomllib
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from tables import Table  # noqa: E402

VERDICTS = ['steady', 'clustered', 'ordered', 'collapse', 'overlap', 'failed', 'banded']  # code = index
CLUSTERED = 3.0     # density contrast / random contrast beyond which a run is called clustered
BANDED = 3.0        # profile deviation / thermal noise beyond which a run is called banded


def crystallised_threshold(summary):
    """The Q6 above which edstat summary calls a final state a crystal, as its notes state it (the
    rule is edstat's, common/hard_spheres.hpp; this only quotes it)."""
    for note in summary.notes:
        match = re.search(r'crystallised if Q6 > ([0-9.]+)', note)
        if match:
            return match.group(1)
    raise SystemExit(f'{summary.path}: no "crystallised if Q6 > ..." note (an older edstat?)')


def verdict(outcome_lines, row):
    status = int(outcome_lines[0].split()[1])
    message = ' '.join(outcome_lines[1:])
    if status != 0:
        if 'collapse' in message:
            return 'collapse', message
        if 'overlap' in message:
            return 'overlap', message
        return 'failed', message or f'exit status {status}'
    if row['crystallised'] == 1:
        return 'ordered', ''
    if row['density_contrast'] > CLUSTERED * row['density_contrast_random']:
        return 'clustered', ''
    if row['profile_deviation'] > BANDED * row['profile_deviation_random']:
        return 'banded', ''
    return 'steady', ''


def number(x):
    return repr(float(x)) if isinstance(x, float) and math.isfinite(x) else 'nan'


def main():
    directory, runs = Path(sys.argv[1]), sys.argv[2:]
    summary_path = directory / 'tables' / 'stability-runs.tsv'
    summary = Table(summary_path) if summary_path.exists() else None
    completed = {r['run']: r for r in summary.records()} if summary else {}
    ordered_q6 = crystallised_threshold(summary) if summary else '(no completed run)'
    lines = ['# study/stability.py ' + ' '.join(runs),
             '# verdict per sheared outcome run: ' + ', '.join(VERDICTS) + ' (rules in study/stability.py);',
             f'# clustered: density_contrast > {CLUSTERED} x density_contrast_random; ordered: Q6 > {ordered_q6}; '
             f'banded: profile_deviation > {BANDED} x profile_deviation_random',
             '# code: index of the verdict in that list; T_over_shear2, Q6, max_overlap of completed runs (nan otherwise)',
             '# columns: run restitution[1] packing_fraction[1] tc_time[tau] code[1] verdict T_over_shear2[m d^2] '
             'Q6[1] density_contrast[1] density_contrast_random[1] profile_deviation[d/tau] '
             'profile_deviation_random[d/tau] max_overlap[d]',
             '\t'.join(['run', 'restitution', 'packing_fraction', 'tc_time', 'code', 'verdict', 'T_over_shear2', 'Q6',
                        'density_contrast', 'density_contrast_random', 'profile_deviation', 'profile_deviation_random',
                        'max_overlap'])]
    for run in sorted(runs):
        config = tomllib.loads((directory / 'configs' / f'{run}.toml').read_text())
        outcome = (directory / 'outcomes' / f'{run}.txt').read_text().splitlines()
        row = completed.get(run)
        if int(outcome[0].split()[1]) == 0 and row is None:
            raise SystemExit(f'stability.py: {run} completed but is not in {summary_path}')
        name, _ = verdict(outcome, row)
        values = [row[k] if row else float('nan') for k in ('T_over_shear2', 'Q6', 'density_contrast',
                                                             'density_contrast_random', 'profile_deviation',
                                                             'profile_deviation_random', 'max_overlap')]
        lines.append('\t'.join([run, number(config['dynamics']['restitution']),
                                number(config['system']['packing_fraction']), number(config['dynamics']['tc_time']),
                                str(VERDICTS.index(name)), name] + [number(v) for v in values]))
    out = directory / 'tables' / 'stability.tsv'
    partial = out.with_suffix('.tsv.partial')
    partial.write_text('\n'.join(lines) + '\n')
    partial.replace(out)


if __name__ == '__main__':
    main()
