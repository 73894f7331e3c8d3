#!/usr/bin/python3
"""The experiment preset's results (edstat track and edstat balance tables of its channels), shown
in the paper's report: the section "The experiment, simulated" and the experiment's claims.

Tracks by name (study/presets/experiment.toml): `sheared` (the camera's exact centres),
`sheared-noisy` (with the paper's centroid noise d/20: the experiment's view) and `unsheared`
(both walls smooth, at rest)."""
import math
from pathlib import Path

from tables import Table, make_list, markdown_table, number, set_members, with_error

# The density peaks the paper reports (Fig. 1c, Fig. 2 layers), in d from the rough wall.
PAPER_PEAKS = (1.57, 2.54, 3.49, 4.48)
# A correlation is "negative" where it stands this many errors below zero.
NEGATIVE_SIGMAS = 3.0


def density_peaks(density, beyond, count=4, window=0.3, smoothing=5):
    """The first `count` peaks of the density profile beyond s = `beyond`: the s where its moving
    average over `smoothing` bins is the highest within `window` either side; nan for those missing
    (the layering has died out)."""
    s, n = density.column('s'), density.column('density')
    half = smoothing // 2
    smooth = [sum(n[max(0, j - half):j + half + 1]) / len(n[max(0, j - half):j + half + 1]) for j in range(len(n))]
    peaks = []
    for j in range(len(s)):
        if s[j] <= beyond or smooth[j] <= 0:
            continue
        around = [smooth[k] for k in range(len(s)) if abs(s[k] - s[j]) <= window]
        if smooth[j] >= max(around) and (not peaks or s[j] - peaks[-1] > window):
            peaks.append(s[j])
    return (peaks + [float('nan')] * count)[:count]


def decay(strain, psi, level=math.exp(-1.0)):
    """The first strain (or time) at which psi falls below `level`, linear between lags."""
    for j in range(1, len(psi)):
        if psi[j] < level:
            return strain[j - 1] + (level - psi[j - 1]) * (strain[j] - strain[j - 1]) / (psi[j] - psi[j - 1])
    return float('nan')


class Experiment:
    """One built experiment preset (or a preset with the same tracks, such as CI's miniature)."""

    TRACKS = ('sheared', 'sheared-noisy', 'unsheared')

    @staticmethod
    def built(directory):
        tables = Path(directory or '') / 'tables'
        return bool(directory) and (tables / 'balance.tsv').exists() and all(
            (tables / f'track-{t}' / 'layers.tsv').exists() for t in Experiment.TRACKS)

    def __init__(self, directory):
        self.dir = Path(directory)
        tables = self.dir / 'tables'
        self.balance = {r['run']: r for r in Table(tables / 'balance.tsv').records()}
        timing_path = tables / 'channel-timing.tsv'
        self.timing = {r['run']: r for r in Table(timing_path).records()} if timing_path.exists() else {}
        self.layers = {t: Table(tables / f'track-{t}' / 'layers.tsv').records() for t in self.TRACKS}
        self.psi = {t: [Table(p) for p in sorted((tables / f'track-{t}').glob('psi-layer-*.tsv'),
                                                  key=lambda p: int(p.stem.rsplit('-', 1)[1]))] for t in self.TRACKS}
        self.msd = {t: [Table(p) for p in sorted((tables / f'track-{t}').glob('msd-layer-*.tsv'),
                                                  key=lambda p: int(p.stem.rsplit('-', 1)[1]))] for t in self.TRACKS}
        self.density = {t: Table(tables / f'track-{t}' / 'density.tsv') for t in self.TRACKS}
        # Beyond the beads' centres (s = 1/2, and the free spheres sunk between them) by the rough
        # wall; beyond the contact layer (s = 1/2 + 0.3) by the smooth one.
        self.peaks = density_peaks(self.density['sheared'], 1.0)
        self.still_peaks = density_peaks(self.density['unsheared'], 0.8)

    def figure(self, name):
        return f'../{self.dir.name}/figures/{name}.pdf'

    def run(self, track):
        """The balance row of the (first) run of the set a track analyses."""
        analysed = make_list(self.dir, 'PRESET_TRACK_SET_' + track)[0]
        return self.balance[set_members(self.dir)[analysed][0] + '.h5']

    # ---------------------------------------------------------------- the section

    def section(self):
        sheared, unsheared = self.run('sheared'), self.run('unsheared')
        cost = ''
        if self.timing:
            seconds = sum(r['wall_s'] for r in self.timing.values())
            collisions = sum(r['collisions'] for r in self.timing.values())
            cost = (f' The two channels took {number(collisions)} collisions in {number(seconds / 60, 2)} minutes '
                    f'({number(collisions / seconds)} collisions/s on one core).')
        parts = [
            'The paper\'s experiment, as a scene of the engine (`[scene] geometry = "channel"`, engine/channel.hpp): a '
            f"channel {number(sheared['width'])} $d$ wide between a plate carrying {int(sheared['beads'])} fixed beads (a "
            'saturated random monolayer, as the experiment\'s glued beads) and a flat smooth wall; x, along gravity, and '
            f"z periodic; {int(sheared['free_spheres'])} free spheres, $\\phi \\approx 0.59$ on average, $e = 0.9$, no "
            'interstitial fluid, no friction, no rotation. Units $d$, $m$ and $\\sqrt{d/g}$. The virtual camera takes '
            'every centre 100 times per unit time; edstat track applies the experiment\'s method to it (layers 1 $d$ '
            'wide from the plate, a particle counted only while its centre is inside a layer, velocities from '
            'displacements over the time in which the layer\'s mean flow moves 0.1 $d$) and, over the same pairs, the '
            'true instantaneous velocities.' + cost,
            '',
            f"**The drive.** Over production the rough wall's shear force is "
            f"{with_error(sheared['force_ratio'], sheared['force_ratio_err'])} of the weight and the dissipation "
            f"{with_error(sheared['power_ratio'], sheared['power_ratio_err'])} of gravity's power (means over blocks, "
            f"standard errors): {self.steadiness(sheared)}. The mean flow is "
            f"{number(sheared['mean_flow'])} $\\sqrt{{gd}}$; it is sheared only within a few $d$ of the rough wall and "
            'slides as a plug along the smooth one (panel b).',
            '',
            f'![The experiment, simulated: (b) the mean flow and the strain rate across the channel, (c) the number '
            f'density by the rough wall (driven) and by a smooth one (at rest); dashed, the paper\'s peaks.]'
            f'({self.figure("exp_fig1")})',
            '',
            '**Layering.** The density peaks of the layers by the rough wall against the paper\'s:',
            '',
            self.layering_table(),
            '',
            f'![$\\psi$ averaged over x and z in the layers by the rough wall: (a, b) sheared, by the experiment\'s '
            f'method with centroid noise $d/20$ (symbols) and the true $\\psi$ of the same particles (lines); (c) '
            f'the unsheared channel.]({self.figure("exp_fig2")})',
            '',
            '**The bias of the experiment\'s method.** Per layer: the strain at which $\\psi$ (x and z averaged) first '
            'falls below $1/e$, and its least value, by the displacement method with the paper\'s noise, without '
            'noise, and from the true velocities (delete-one-block jackknife errors):',
            '',
            self.bias_table(),
            '',
            self.bias_verdict(),
            '',
            '**The unsheared counterpart.** Both walls smooth, at rest, elastic (between smooth walls gravity drops out '
            'of every relative motion, and at $e < 1$ nothing would feed the fluctuations):',
            '',
            self.unsheared_table(),
            '',
            f'![The symbols of Fig. 4: mean squared displacement per direction in the layers at 1.5 and 4.5 $d$ from '
            f'the rough wall, by the experiment\'s tracking, against the layer\'s strain.]({self.figure("exp_fig4")})',
            '',
            '**Planar order by the wall.** $q_6$ of each layer\'s centres in the vorticity plane (x-z, periodic '
            'Delaunay bonds) and in the shear plane (x-y, slabs 1 $d$ thick in z), against the paper\'s 0.075 by the '
            'wall, below 0.03 a few $d$ away, and about 0.1 in the shear plane. A disordered layer of $B$ bonds '
            'shows $q_6 \\approx 1/\\sqrt{B}$ by noise alone; $|\\psi_6|^2$ is free of it.',
            '',
            self.q6_table(),
        ]
        return '\n'.join(parts)

    @staticmethod
    def steadiness(run):
        """Whether the balances close within three errors, said in words. The momentum balance makes
        1 - force_ratio the mean flow's acceleration in units of g."""
        off = [(1.0 - run[k], run[k + '_err']) for k in ('force_ratio', 'power_ratio')]
        if all(abs(gap) <= 3 * error for gap, error in off):
            return 'within three errors of each the flow neither accelerates nor slows'
        gap = off[0][0]
        return (f"not yet steady: the mean flow still {'accelerates' if gap > 0 else 'decelerates'} at "
                f"{number(100 * abs(gap), 2)} % of g (one minus the force ratio), and the energy balance is "
                f"{number(abs(off[1][0]) / off[1][1], 2)} errors from closing")

    def layering_table(self):
        rows = [[str(k), number(paper), number(sheared), number(sheared - paper, 2), number(still)]
                for k, (paper, sheared, still) in enumerate(zip(PAPER_PEAKS, self.peaks, self.still_peaks), start=1)]
        return (markdown_table(['peak', 'paper ($d$)', 'rough wall, driven', 'difference', 'smooth wall, at rest'], rows) +
                '\n\nThe peaks are the first four maxima of the density profile (five 0.05 $d$ bins averaged, each '
                'the highest within 0.3 $d$) beyond $s$ = 1 by the rough wall, and beyond the contact layer ($s$ = '
                '0.8) by the smooth one, whose contact plane lies at $s$ = 1/2; -- where the profile has none.')

    def bias_rows(self):
        noisy, exact = self.layers['sheared-noisy'], self.layers['sheared']
        rows = []
        for k in range(1, min(len(noisy), 6)):
            n, e = noisy[k], exact[k]
            rows.append({
                'layer': k, 'strain_rate': e['strain_rate'], 'frames': e['frames_per_velocity'],
                'noisy': (n['decay_strain'], n['decay_strain_err']), 'exact': (e['decay_strain'], e['decay_strain_err']),
                'true': (e['true_decay_strain'], e['true_decay_strain_err']),
                'noisy_min': (n['psi_min'], n['psi_min_err']), 'exact_min': (e['psi_min'], e['psi_min_err']),
                'true_min': (e['true_psi_min'], e['true_psi_min_err'])})
        return rows

    def bias_table(self):
        rows = [[f"{r['layer']} .. {r['layer'] + 1}", number(r['strain_rate']), str(int(r['frames'])),
                 with_error(*r['noisy']), with_error(*r['exact']), with_error(*r['true']),
                 with_error(*r['noisy_min']), with_error(*r['exact_min']), with_error(*r['true_min'])]
                for r in self.bias_rows()]
        return markdown_table(['layer ($d$)', '$\\dot\\gamma$', 'frames', '$1/e$ strain: method, noise',
                               'method, exact', 'true', 'least $\\psi$: method, noise', 'method, exact', 'true'], rows)

    def bias_verdict(self):
        rows = self.bias_rows()
        def ratio(a, b):
            return a[0] / b[0] if b[0] > 0 else float('nan')
        noisy = [ratio(r['noisy'], r['true']) for r in rows]
        exact = [ratio(r['exact'], r['true']) for r in rows]
        negative_true = [r['layer'] for r in rows if r['true_min'][0] < -NEGATIVE_SIGMAS * r['true_min'][1]]
        negative_noisy = [r['layer'] for r in rows if r['noisy_min'][0] < -NEGATIVE_SIGMAS * r['noisy_min'][1]]
        hidden = [k for k in negative_true if k not in negative_noisy]
        false = [k for k in negative_noisy if k not in negative_true]
        span = lambda v: f'{number(min(v), 2)} .. {number(max(v), 2)}' if v else '--'
        text = (f'Against the true decay strain, the experiment\'s method gives {span(noisy)} times it with the '
                f'paper\'s noise and {span(exact)} times it without noise (layers 1..{len(rows)}). ')
        text += ('The displacement interval alone lengthens the decay (it averages the velocity over a stretch of '
                 'its own memory); the centroid noise, uncorrelated between frames, adds a variance to $\\psi(0)$ '
                 'alone and so shortens it, and anticorrelates successive velocities that share a frame. '
                 if exact and min(exact) > 1 and noisy and min(noisy) < max(exact) else '')
        def layers(ks):
            return 'no layer' if not ks else ('layer ' if len(ks) == 1 else 'layers ') + ', '.join(map(str, ks))
        text += (f'A negative region of the true $\\psi$ ({NEGATIVE_SIGMAS:g} errors below zero) lies in '
                 f'{layers(negative_true)}; the method with noise shows one in {layers(negative_noisy)}')
        if hidden:
            text += f', so it hides the true one in {layers(hidden)}'
        if false:
            text += f': in {layers(false)} it is the noise\'s own'
        return text + '.'

    def unsheared_table(self):
        still, sheared = self.layers['unsheared'], self.layers['sheared']
        rows = []
        for k in range(1, min(len(still), 6)):
            s, d = still[k], sheared[k]
            negative = s['true_psi_min'] < -NEGATIVE_SIGMAS * s['true_psi_min_err']
            rows.append([f'{k} .. {k + 1}', with_error(s['true_decay_time'], s['true_decay_time_err']),
                         with_error(d['true_decay_time'], d['true_decay_time_err']),
                         with_error(s['true_psi_min'], s['true_psi_min_err']), 'yes' if negative else 'no'])
        return markdown_table(['layer ($d$)', '$1/e$ time, at rest', '$1/e$ time, sheared', 'least $\\psi$, at rest',
                               'crosses zero'], rows)

    def q6_table(self):
        rows = []
        for k, (s, u) in enumerate(zip(self.layers['sheared'], self.layers['unsheared'])):
            if k > 5:
                break
            row = [f'{k} .. {k + 1}']
            for r in (s, u):
                for name in ('q6_xz', 'psi6_squared_xz', 'q6_xy', 'psi6_squared_xy'):
                    row.append(with_error(r.get(name, float('nan')), r.get(name + '_err', float('nan'))))
            rows.append(row)
        return markdown_table(['layer ($d$)', 'driven $q_6$ (x-z)', '$|\\psi_6|^2$ (x-z)', '$q_6$ (x-y)',
                               '$|\\psi_6|^2$ (x-y)', 'at rest $q_6$ (x-z)', '$|\\psi_6|^2$ (x-z)', '$q_6$ (x-y)',
                               '$|\\psi_6|^2$ (x-y)'], rows)

    # ---------------------------------------------------------------- the claims

    def component_decay(self, track, k, component):
        t = self.psi[track][k]
        return decay(t.column('strain'), t.column('true_' + component))

    def claims(self, texts):
        """The paper's experimental claims (report.py's EXPERIMENT_CLAIMS, in its order), judged."""
        exact, still = self.layers['sheared'], self.layers['unsheared']
        rows = []
        # 1. psi_ii within about 1/gamma-dot; psi_yy faster by the wall.
        strains = [exact[k]['true_decay_strain'] for k in range(1, 5)]
        yy = [self.component_decay('sheared', k, 'psi_yy') for k in range(1, 5)]
        xx = [self.component_decay('sheared', k, 'psi_xx') for k in range(1, 5)]
        holds = all(s < 1 for s in strains) and yy[0] < xx[0]
        rows.append([texts[0], f'1/e strain, layers 1-4: {", ".join(number(s, 2) for s in strains)}; layer 1 '
                     f'$\\psi_{{yy}}$ {number(yy[0], 2)} against $\\psi_{{xx}}$ {number(xx[0], 2)}',
                     'supported' if holds else 'not supported', 'true $\\psi$ per layer: $1/e$ strain below 1 in layers '
                     '1-4, and $\\psi_{yy}$ first in layer 1'])
        # 2. sheared faster than unsheared, which turns negative.
        faster = all(exact[k]['true_decay_time'] < still[k]['true_decay_time'] for k in range(1, 5))
        negative = [k for k in range(1, 5) if still[k]['true_psi_min'] < -NEGATIVE_SIGMAS * still[k]['true_psi_min_err']]
        rows.append([texts[1], f'1/e time sheared / at rest, layers 1-4: ' + ', '.join(
            number(exact[k]['true_decay_time'] / still[k]['true_decay_time'], 2) for k in range(1, 5)) +
            f'; at rest negative in layers {", ".join(map(str, negative)) or "none"}',
            'supported' if faster and len(negative) == 4 else 'not supported',
            f'true $\\psi$: sheared $1/e$ time shorter in layers 1-4, and the unsheared least $\\psi$ '
            f'{NEGATIVE_SIGMAS:g} errors below zero in each'])
        # 3. exponential against power laws: no fit of the layers' psi here.
        rows.append([texts[2], 'no fit of the layers\' $\\psi$', 'untestable here: the track tables are not fitted yet',
                     'the paper\'s Fig. 2b'])
        # 4. q6 by the wall and away; shear plane.
        q_wall, q_away = exact[1].get('q6_xz', float('nan')), [exact[k].get('q6_xz', float('nan')) for k in (3, 4, 5)]
        q_shear = exact[1].get('q6_xy', float('nan'))
        shown = (f'x-z: layer 1 {number(q_wall, 2)}, layers 3-5 {", ".join(number(q, 2) for q in q_away)}; '
                 f'x-y layer 1 {number(q_shear, 2)}')
        errors = [exact[k].get('q6_xz_err', float('nan')) for k in (1, 3, 4, 5)]
        falls = all(q_wall - q > 2 * math.hypot(errors[0], e) for q, e in zip(q_away, errors[1:]))
        holds = falls and all(q < 0.03 + 2 * e for q, e in zip(q_away, errors[1:]))
        rows.append([texts[3], shown, 'supported' if holds else 'not supported',
                     'driven channel, exact centres: $q_6$ (x-z) of layer 1 above each of layers 3-5 by 2 errors, and '
                     'those below 0.03 within 2 errors (the shear plane is shown, not judged)'])
        # 5. layering by the wall, sub-diffusive across the gradient there.
        msd = self.msd['sheared'][1]
        t, y = msd.column('strain'), msd.column('msd_y')
        late = [j for j in range(len(t)) if t[j] > 0 and y[j] > 0]
        slope = (math.log(y[late[-1]]) - math.log(y[late[len(late) // 2]])) / (
            math.log(t[late[-1]]) - math.log(t[late[len(late) // 2]])) if len(late) > 3 else float('nan')
        peaks = self.peaks
        rows.append([texts[4], f'density peaks {", ".join(number(p, 3) for p in peaks)} $d$; layer 1 '
                     f'MSD$_y$ late slope {number(slope, 2)}',
                     ('supported, but by the method itself: a sphere counted only while inside its 1 $d$ layer '
                      'cannot move more than 1 $d$ across it, so MSD$_y$ saturates in any layer' if slope < 0.9
                      else 'not supported'),
                     'four density peaks by the rough wall, and MSD$_y$ of layer 1 rising slower than linearly (log '
                     'slope below 0.9) over the second half of its lags'])
        return rows
