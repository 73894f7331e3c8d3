#!/usr/bin/python3
"""Reading edstat tables and printing numbers for the report: the one reader of tables in study/."""
import math
from pathlib import Path


class Table:
    """A table of edstat or of study/: '#' notes (the units in '# columns:'), one header row of
    column names, then tab-separated rows."""

    def __init__(self, path):
        self.path = Path(path)
        self.notes, self.rows, self.names = [], [], None
        for line in self.path.read_text().splitlines():
            if line.startswith('#'):
                self.notes.append(line[2:])
            elif not line.strip():
                continue
            elif self.names is None:
                self.names = line.split('\t')
            else:
                self.rows.append([self.parse(v) for v in line.split('\t')])
        if self.names is None:
            raise SystemExit(f'{self.path}: no header row of column names (a table from an older edstat?)')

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


def pairs(path):
    """{group: [run, ...]} from a two-column run<TAB>group list that edpreset writes, in its order."""
    groups = {}
    for line in Path(path).read_text().splitlines():
        if line and not line.startswith('#'):
            run, group = line.split('\t')
            groups.setdefault(group, []).append(run)
    return groups


def ladder_groups(preset_dir):
    """{ladder: [run, ...]} from ladders.tsv."""
    return pairs(Path(preset_dir) / 'ladders.tsv')


def set_members(preset_dir):
    """{set: [run, ...]} from sets.tsv: each state point and the replicas pooled into it."""
    return pairs(Path(preset_dir) / 'sets.tsv')


def run_parameters(preset_dir, name='parameters.tsv'):
    """{run: record} of what each run was made with, as its run file states it (tables/parameters.tsv,
    `edstat summary --parameters`): start, correlator, N, phi, lengths, sampling, the box edge and the
    hard-sphere values of its state point. The scripts read these and never the configs edpreset wrote."""
    records = {r['run']: r for r in Table(Path(preset_dir) / 'tables' / name).records()}
    for r in records.values():
        for key in ('N', 'seed', 'blocks'):
            r[key] = int(r[key])
    return records


def make_list(preset_dir, variable):
    """The words of one `VARIABLE := ...` line of the make fragment edpreset writes."""
    for line in (Path(preset_dir) / 'preset.mk').read_text().splitlines():
        name, _, words = line.partition(' := ')
        if name == variable:
            return words.split()
    return []


# How a set's row is made from its runs' summary rows: sums, extremes, or (the rest) the mean.
POOLED_SUMS = ('fluid_blocks', 'overlaps', 'wall_s')
POOLED_LARGEST = ('crystallised', 'solid_fraction_max', 'max_overlap')
POOLED_EARLIEST = ('crystallised_at',)


def pooled_record(records):
    """One summary row for a set of replicas: `seeds` lists them; `replicas` counts them."""
    out = {'seeds': [int(r['seed']) for r in records], 'replicas': len(records)}
    for key, first in records[0].items():
        values = [r[key] for r in records]
        if key == 'seed':
            continue  # a mean of seeds means nothing: `seeds` lists them
        if not isinstance(first, float):
            out[key] = first
        elif key in POOLED_SUMS:
            out[key] = sum(values)
        elif key in POOLED_LARGEST:
            out[key] = max(values)
        elif key in POOLED_EARLIEST:
            finite = [v for v in values if not math.isnan(v)]
            out[key] = min(finite) if finite else float('nan')
        else:
            out[key] = sum(values) / len(values)
    return out


def number(x, digits=3):
    """A number as the report prints it: significant digits, TeX-safe."""
    if isinstance(x, str):
        return x
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return '--'
    if float(x).is_integer() and abs(x) < 1e7:
        return str(int(x))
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
