import csv,collections,statistics,sys,subprocess
scen=sys.argv[1] if len(sys.argv)>1 else 'scenarios/thesis-5.2-snet.toml'
import shutil; shutil.rmtree('/tmp/s52x', ignore_errors=True)
subprocess.run(['./target/release/snet','run',scen,'--seeds','1..12','--out','/tmp/s52x'],capture_output=True,check=True)
import glob
f=glob.glob('/tmp/s52x/*.csv')[0]
rows=list(csv.DictReader(open(f)))
by=collections.defaultdict(list)
for r in rows: by[r['config']+r['seed']].append(r)
rs=[];col=0;done=0
for s,v in by.items():
    t=max(float(r['time_s']) for r in v); l=max(float(r['limit_s']) for r in v)
    rs.append(t/l); col+=sum(int(r['collisions']) for r in v); done+=all(r['outcome']=='done' for r in v)
print('ratios',[round(x,2) for x in rs],'mean %.3f'%statistics.mean(rs),'collisions',col,'done',done)
