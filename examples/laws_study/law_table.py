"""Markdown tables of summary.json `laws` (forcechain paper --gather): per μ, one row per number,
one column per law (mean ± sample sd over seeds, (n) when fewer than asked), the range of the
law means, 2·max sd, and the verdict: 'beyond' when range > 2·max sd (the report's rule of its
"Tangential laws compared" section), else 'within'; plus Thornton − exact against 2·max of
their sds (Thornton's alone when the exact law has one pile).  CPU seconds from DIR/*-cellK.time (GNU time "%e s wall %U s user", summed over the
sessions of a resumed cell).
usage: law_table.py DIR [TIMEDIR]"""
import glob, json, math, os, re, sys

ROWS = [
    ('packing_fraction', 'φ (bulk window)', 4),
    ('coordination_mean', 'z at contact', 3),
    ('k_mle', 'P(f) number density, MLE k', 3),
    ('alpha_mle', 'P(f) number density, MLE α', 3),
    ('beta_mle', 'P(f) number density, MLE β', 3),
    ('k', 'P(f) number density, LS k', 3),
    ('alpha', 'P(f) number density, LS α', 3),
    ('beta', 'P(f) number density, LS β', 3),
    ('pf_weighted_k', 'f·P(f) force-weighted, LS k', 3),
    ('pf_weighted_alpha', 'f·P(f) force-weighted, LS α', 3),
    ('pf_weighted_beta', 'f·P(f) force-weighted, LS β', 3),
    ('pf_weighted_peak_f', 'f·P(f) force-weighted, peak α/β', 3),
    ('theta_branch_k', 'θ slope k (rad/f), θ = π/4 + k f on bin means', 4),
    ('steps_to_static', 'steps to static', 0),
    ('cpu_s', 'CPU s per pile (1 thread, GNU time user)', 0),
    ('wall_time_s', 'wall s per pile (run.json; machine load differs)', 0),
]
LAWS = ['linear-coulomb', 'mindlin-no-slip', 'mindlin-deresiewicz', 'mindlin-deresiewicz-exact']

def mean_sd(v):
    if not v:
        return None
    m = sum(v) / len(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else None
    return m, sd, len(v)

def cpu_times(timedir, summary):
    """{(law, mu): [user seconds]} from LAW-cellK.time / exact-cellK.time / p1500-LAW-cellK.time."""
    st = summary['settings']; seeds = st['seeds']; mus = st['friction']
    out = {}
    for p in glob.glob(os.path.join(timedir, '*cell*.time')):
        m = re.match(r'(?:p1500-)?(.+)-cell(\d+)\.time$', os.path.basename(p))
        # a cell interrupted and resumed appends one line per session: its CPU is their sum
        t = re.findall(r'([\d.]+) s wall ([\d.]+) s user', open(p).read())
        if not (m and t):
            continue
        law = 'mindlin-deresiewicz-exact' if m.group(1) == 'exact' else m.group(1)
        k = int(m.group(2))
        if k // seeds < len(mus):
            out.setdefault((law, mus[k // seeds]), []).append(sum(float(u) for _, u in t))
    return out

def main():
    d = sys.argv[1]; timedir = sys.argv[2] if len(sys.argv) > 2 else d
    s = json.load(open(os.path.join(d, 'summary.json')))
    seeds = s['settings']['seeds']
    cpu = cpu_times(timedir, s)
    ens = {(e['law'], e['mu']): e for e in s['laws']['ensembles']}
    mus = sorted({mu for _, mu in ens})
    for mu in mus:
        laws = [l for l in LAWS if (l, mu) in ens]
        print(f'\n### μ = {mu}\n')
        print('| number | ' + ' | '.join(f'{l} ({ens[(l, mu)]["n_seeds"]})' for l in laws)
              + ' | range | 2·max sd | laws differ? | Thornton − exact (2·max sd) |')
        print('|' + '---|' * (len(laws) + 5))
        for key, label, dp in ROWS:
            cells, means, sds, by = [], [], [], {}
            for l in laws:
                e = ens[(l, mu)]
                if key == 'cpu_s':
                    r = mean_sd(cpu.get((l, mu), []))
                elif key in e['mean']:
                    r = (e['mean'][key], e['sd'].get(key), e['n'][key])
                else:
                    r = None
                if r is None:
                    cells.append('—'); continue
                m, sd, n = r
                by[l] = r
                means.append(m)
                if sd is not None:
                    sds.append(sd)
                c = f'{m:.{dp}f}' + (f' ± {sd:.{dp}f}' if sd is not None else '')
                if n < seeds:
                    c += f' ({n})'
                cells.append(c)
            rng = max(means) - min(means) if len(means) > 1 else None
            lim = 2 * max(sds) if sds else None
            verdict = '—' if rng is None or lim is None or key in ('cpu_s', 'wall_time_s') else \
                ('**beyond**' if rng > lim else 'within')
            te = '—'
            a, b = by.get('mindlin-deresiewicz'), by.get('mindlin-deresiewicz-exact')
            if a and b and a[1] is not None and key not in ('cpu_s', 'wall_time_s'):
                # one exact pile: against 2 sd of Thornton's piles alone
                dlt = a[0] - b[0]; lm = 2 * max(a[1], b[1] if b[1] is not None else 0.0)
                te = f'{dlt:+.{dp}f} ({lm:.{dp}f}) ' + ('**beyond**' if abs(dlt) > lm else 'within')
            f = lambda v: '—' if v is None else f'{v:.{dp}f}'
            print(f'| {label} | ' + ' | '.join(cells) + f' | {f(rng)} | {f(lim)} | {verdict} | {te} |')
    miss = [m for m in s['laws']['missing'] if m['dirs']]
    if miss:
        print('\nMissing piles: ' + '; '.join(f'{m["law"]}: {len(m["dirs"])} ({", ".join(x.split("/")[-1] for x in m["dirs"])})' for m in miss))

main()
