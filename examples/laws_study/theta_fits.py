"""θ(f) slope of saved piles from analysis/contacts_f.csv under several estimators, with a
bootstrap over contacts (the within-pile noise).

usage: theta_fits.py [--boot B] [--by-law] PILE_DIR...
  --boot B  also the sd of `bins40` over B resamplings of the pile's contacts (with replacement)
  --by-law  also per law (the pile's parent directory): mean ± sample sd over piles of each
            estimator, and Welch's t of each law against mindlin-deresiewicz

Estimators (rad per unit f; grain-grain contacts, θ of the branch vector to gravity):
  bins40   the report's `theta_branch_k`: 40 linear bins over [0, max f], θ = π/4 + k f,
           least squares on the non-empty bins' means, bins equal (checked against analysis.json)
  bins8    the same on 40 bins of the fixed range [0, 8] (f > 8 dropped): edges independent of max f
  cw40     bins weighted by their contact counts (= per-contact least squares on bin centres)
  contact  per-contact least squares θ = π/4 + k f, each contact once
  trim     bins40 without the contacts above the pile's 99.5th percentile of f
  th_ge2   mean θ (degrees) of the contacts with f ≥ 2
"""
import csv, json, math, os, random, sys

P4 = math.pi / 4
NAMES = ['bins40', 'bins8', 'cw40', 'contact', 'trim', 'th_ge2']


def read(d):
    fs, ts = [], []
    with open(os.path.join(d, 'analysis', 'contacts_f.csv')) as fh:
        for r in csv.DictReader(fh):
            if r['theta_branch_rad'] == '':
                continue  # floor contact: not in θ(f), which counts grain-grain contacts only
            fs.append(float(r['f']))
            ts.append(float(r['theta_branch_rad']))
    return fs, ts


def bins_fit(fs, ts, n=40, fmax=None, weighted=False):
    top = fmax if fmax is not None else max(fs)
    w = top / n
    cnt, sm = [0] * n, [0.0] * n
    for f, t in zip(fs, ts):
        if fmax is not None and f > fmax:
            continue
        k = min(int(f / w), n - 1)
        cnt[k] += 1
        sm[k] += t
    num = den = 0.0
    for k in range(n):
        if cnt[k]:
            c = (k + 0.5) * w
            wt = cnt[k] if weighted else 1.0
            num += wt * c * (sm[k] / cnt[k] - P4)
            den += wt * c * c
    return num / den


def estimators(fs, ts):
    q = sorted(fs)[int(0.995 * len(fs))]
    keep = [(f, t) for f, t in zip(fs, ts) if f <= q]
    strong = [t for f, t in zip(fs, ts) if f >= 2]
    return {
        'bins40': bins_fit(fs, ts),
        'bins8': bins_fit(fs, ts, fmax=8.0),
        'cw40': bins_fit(fs, ts, weighted=True),
        'contact': sum(f * (t - P4) for f, t in zip(fs, ts)) / sum(f * f for f in fs),
        'trim': bins_fit([f for f, _ in keep], [t for _, t in keep]),
        'th_ge2': math.degrees(sum(strong) / len(strong)),
    }


def fmt(k, v):
    return '%.1f' % v if k == 'th_ge2' else '%.4f' % v


def msd(v):
    m = sum(v) / len(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else float('nan')
    return m, sd


def summary(groups):
    print('\nlaw (piles)', *NAMES, sep='\t')
    ref = groups.get('mindlin-deresiewicz')
    for law, es in sorted(groups.items()):
        cells = []
        for k in NAMES:
            m, sd = msd([e[k] for e in es])
            cell = '%s ± %s' % (fmt(k, m), fmt(k, sd))
            if ref and law != 'mindlin-deresiewicz' and len(es) > 1 and len(ref) > 1:
                mr, sr = msd([e[k] for e in ref])
                cell += ' (t %.1f)' % ((m - mr) / math.sqrt(sd ** 2 / len(es) + sr ** 2 / len(ref)))
            cells.append(cell)
        print('%s (%d)' % (law, len(es)), *cells, sep='\t')


def main():
    args = sys.argv[1:]
    boot, by_law = 0, False
    while args and args[0].startswith('--'):
        if args[0] == '--boot':
            boot, args = int(args[1]), args[2:]
        elif args[0] == '--by-law':
            by_law, args = True, args[1:]
        else:
            sys.exit('unknown option ' + args[0])
    groups = {}
    print('pile', *NAMES, 'fmax', 'boot_sd_bins40' if boot else '', sep='\t')
    for d in args:
        fs, ts = read(d)
        e = estimators(fs, ts)
        ref = json.load(open(os.path.join(d, 'analysis', 'analysis.json')))['angle']['branch']['fit_k']
        assert abs(e['bins40'] - ref) < 1e-9, (d, e['bins40'], ref)
        extra = ''
        if boot:
            rng = random.Random(1)
            n, ks = len(fs), []
            for _ in range(boot):
                idx = [rng.randrange(n) for _ in range(n)]
                ks.append(bins_fit([fs[i] for i in idx], [ts[i] for i in idx]))
            extra = '%.4f' % msd(ks)[1]
        groups.setdefault(os.path.basename(os.path.dirname(os.path.normpath(d))), []).append(e)
        print(d, *(fmt(k, e[k]) for k in NAMES), '%.1f' % max(fs), extra, sep='\t')
    if by_law:
        summary(groups)


main()
