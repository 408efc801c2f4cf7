import sys, time, tracemalloc, gc
from pathlib import Path
from railload_ros.core.params import load_params, default_params_path
from railload_ros.synth import synthesize, write_bag
from railload_ros.fleet.task import BagJob, write_streamed
from railload_ros.analysis import analyze, table
out = Path('/tmp/memchk'); out.mkdir(exist_ok=True)
params = load_params()
for cycles in (1, 4):
    bag = out / f'b{cycles}'
    if not bag.exists():
        write_bag(synthesize(params, scenario='paper', cycles=cycles, seed=4), bag, truth=False)
    for chunk in (1024, 4096):
        job = BagJob(str(bag), f'b{cycles}', str(out / 'o'), str(default_params_path()), 'd')
        gc.collect(); tracemalloc.start()
        a = write_streamed(job, 'k', chunk=chunk)
        cur, peak = tracemalloc.get_traced_memory(); tracemalloc.stop()
        print(cycles, chunk, len(a.t), 'peak MB', peak / 1e6, 'per sample', peak / len(a.t))
    gc.collect(); tracemalloc.start()
    w = analyze(bag, params); v = table(w)
    cur, peak = tracemalloc.get_traced_memory(); tracemalloc.stop()
    print('whole', len(w.t), peak / 1e6, peak / len(w.t)); del w, v
