# §5.3 S-Net shuttle against its limit (issue 22): for a scenario file, robots N and trips T,
# run seeds 1..12 and print the mean over robots and seeds of time_s / limit_s (per robot:
# T round trips at max_speed), the team ratio (last robot's time over the largest limit,
# mean over seeds), robots done and collisions (home_miss is in metrics.json, not the CSV).
# usage: python3 2026-12-23-shuttle-limit.py FILE N T [noise_variance]
import csv, glob, re, shutil, statistics, subprocess, sys
scen, n, t = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
noise = sys.argv[4] if len(sys.argv) > 4 else None
text = open(scen).read()
text = re.sub(r'count = 2\nspacing', f'count = {n}\nspacing', text)
text = re.sub(r'trips = \d+', f'trips = {t}', text)
if noise is not None:
    text = re.sub(r'noise_variance = [0-9.]+', f'noise_variance = {noise}', text)
open('/tmp/shuttle-variant.toml', 'w').write(text)
shutil.rmtree('/tmp/shuttle-out', ignore_errors=True)
subprocess.run(['./target/release/snet', 'run', '/tmp/shuttle-variant.toml', '--seeds', '1..12',
                '--out', '/tmp/shuttle-out'], capture_output=True, check=True)
rows = list(csv.DictReader(open(glob.glob('/tmp/shuttle-out/*.csv')[0])))
by = {}
for r in rows:
    by.setdefault(r['seed'], []).append(r)
per = [float(r['time_s']) / float(r['limit_s']) for r in rows]
team = [max(float(r['time_s']) for r in v) / max(float(r['limit_s']) for r in v) for v in by.values()]
done = sum(r['outcome'] == 'done' for r in rows)
col = sum(int(r['collisions']) for r in rows)
print(f'{scen} robots {n} trips {t} noise {noise or 0}: per-robot mean {statistics.mean(per):.3f} '
      f'team mean {statistics.mean(team):.3f} done {done}/{len(rows)} '
      f'collisions {col}')
