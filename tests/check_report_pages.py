#!/usr/bin/env python3
"""Checks a study report as a reader sees it, page by page (pdftotext): A4 paper; each figure's
caption on the page of its heading (no heading left alone at the foot of a page, no figure floated
away); captions named as the headings name the figures, never LaTeX's "Figure N"; the engine
version on the title page; the paper cited with its arXiv id.

Usage: check_report_pages.py REPORT.pdf   (exit 1 naming each failure)"""
import subprocess
import sys

# (heading, the first words of its figure's caption), as study/report.md writes them.
FIGURES = [
    ('Fig. 3a: elastic spheres at equilibrium', 'Fig. 3a, from the fluid.'),
    ('Fig. 3a as the paper made it: a crystal', 'Fig. 3a from FCC.'),
    ('Fig. 3b: sheared inelastic spheres', 'Fig. 3b.'),
    ('The local exponent of ψ', 'Local exponents.'),
    ('The three components of ψ under shear', 'The components.'),
    ('Fig. 4: mean squared displacement under shear', 'Fig. 4.'),
]


def pages(pdf):
    info = subprocess.run(['pdfinfo', pdf], capture_output=True, text=True, check=True).stdout
    count = int(next(line.split()[1] for line in info.splitlines() if line.startswith('Pages:')))
    size = next(line for line in info.splitlines() if line.startswith('Page size:'))
    texts = [subprocess.run(['pdftotext', '-f', str(p), '-l', str(p), pdf, '-'], capture_output=True, text=True,
                            check=True).stdout for p in range(1, count + 1)]
    return size, texts


def main():
    pdf = sys.argv[1]
    size, texts = pages(pdf)
    failures = []
    if '(A4)' not in size:
        failures.append(f'the paper is not A4: {size}')
    for heading, caption in FIGURES:
        on = [p + 1 for p, text in enumerate(texts) if heading in text.splitlines()]
        with_caption = [p + 1 for p, text in enumerate(texts) if any(l.startswith(caption) for l in text.splitlines())]
        if len(on) != 1 or len(with_caption) != 1:
            failures.append(f'"{heading}" on pages {on}, its caption "{caption}" on pages {with_caption}: '
                            'expected once each')
        elif on != with_caption:
            failures.append(f'"{heading}" is on page {on[0]} but its figure is on page {with_caption[0]}')
    for p, text in enumerate(texts):
        if any(line.startswith('Figure ') and ':' in line[:12] for line in text.splitlines()):
            failures.append(f'page {p + 1}: a caption numbered "Figure N:" (the headings name the figures)')
    if 'engine edsim ' not in texts[0]:
        failures.append('the title page does not say which engine made the data')
    if 'arXiv:0811.2848' not in ''.join(texts):
        failures.append('the paper is not cited with its arXiv id')
    for failure in failures:
        print(f'{pdf}: {failure}', file=sys.stderr)
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
