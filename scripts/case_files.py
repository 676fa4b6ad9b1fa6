"""The per-case results of a `motomu run` output directory (DIR/cases/*.jsonl, one file per
shard: a header line with the run, then one case per line), for the table scripts beside this
file. Standard library only."""
import glob
import json
import sys


def load(directory):
    """(run, cases): the run header of the first shard and every case by its id; exits naming
    the directory when it has no case files."""
    run, cases = None, {}
    for path in sorted(glob.glob(directory + "/cases/*.jsonl")):
        with open(path) as f:
            lines = f.read().splitlines()
        header = json.loads(lines[0])
        run = run or header["run"]
        for line in lines[1:]:
            if line.strip():
                c = json.loads(line)
                cases[c["id"]] = c
    if run is None:
        sys.exit("no cases/*.jsonl in " + directory)
    return run, cases
