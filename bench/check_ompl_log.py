#!/usr/bin/env python3
"""check_ompl_log.py LOG... [--csv maps.csv] - reads OMPL benchmark logs
by the grammar of OMPL's doc/markdown/benchmark.md ("The benchmark logfile
format"), strictly: every count matches what follows, every run line has
one value per property, values parse as their declared type, enum values
are in range. Then loads them into SQLite with the tables OMPL's
ompl_benchmark_statistics.py makes (experiments, plannerConfigs, enums,
runs) and, with --csv, checks that every run's length and time equal the
same run's row in gadpp-bench-plan's maps.csv. Exit 0, or 1 naming the file,
line and problem. Written apart from ompl_log.c, from the grammar alone."""
import csv
import math
import sqlite3
import sys


class Bad(Exception):
    pass


class Lines:
    def __init__(self, path):
        self.path = path
        with open(path) as f:
            self.lines = f.read().split('\n')
        if self.lines and self.lines[-1] == '':
            self.lines.pop()
        self.i = 0

    def peek(self):
        return self.lines[self.i] if self.i < len(self.lines) else None

    def next(self, what):
        if self.i >= len(self.lines):
            raise Bad('%s: end of file, expected %s' % (self.path, what))
        self.i += 1
        return self.lines[self.i - 1]

    def fail(self, msg):
        raise Bad('%s:%d: %s' % (self.path, self.i, msg))

    def count(self, suffix):
        line = self.next('"N%s"' % suffix)
        if not line.endswith(suffix):
            self.fail('expected "N%s", got %r' % (suffix, line))
        n = line[:-len(suffix)]
        if not n.isdigit():
            self.fail('count %r is not a whole number' % n)
        return int(n)

    def number(self, suffix, integer=False):
        line = self.next('"X%s"' % suffix)
        if not line.endswith(suffix):
            self.fail('expected "X%s", got %r' % (suffix, line))
        v = line[:-len(suffix)]
        try:
            return int(v) if integer else float(v)
        except ValueError:
            self.fail('%r is not a number' % v)

    def multiline(self):
        if self.next('"<<<|"') != '<<<|':
            self.fail('expected "<<<|"')
        text = []
        while True:
            line = self.next('"|>>>"')
            if line == '|>>>':
                return '\n'.join(text)
            text.append(line)


def parse(path):
    L = Lines(path)
    log = {'path': path}
    first = L.peek() or ''
    words = first.split()
    if len(words) == 3 and words[1] == 'version':
        L.next('version')
        log['version'] = words[0] + ' ' + words[2]
    line = L.next('"Experiment NAME"')
    if not line.startswith('Experiment ') or len(line.split()) != 2:
        L.fail('expected "Experiment NAME" (one word), got %r' % line)
    log['name'] = line.split()[1]
    log['props'] = {}
    if (L.peek() or '').endswith(' experiment properties'):
        for _ in range(L.count(' experiment properties')):
            line = L.next('an experiment property')
            if ' = ' not in line:
                L.fail('expected "name TYPE = value"')
            left, value = line.split(' = ', 1)
            name, typ = left.rsplit(' ', 1)
            if typ not in ('REAL', 'INTEGER'):
                L.fail('experiment property type %r' % typ)
            log['props'][name] = (typ, int(value) if typ == 'INTEGER' else float(value))
    line = L.next('"Running on HOST"')
    if not line.startswith('Running on ') or len(line.split()) != 3:
        L.fail('expected "Running on HOST"')
    log['host'] = line.split()[2]
    line = L.next('"Starting at DATE"')
    if not line.startswith('Starting at ') or len(line.split()) < 3:
        L.fail('expected "Starting at DATE"')
    log['setup'] = L.multiline()
    if L.peek() == '<<<|':
        log['cpuinfo'] = L.multiline()
    log['seed'] = L.number(' is the random seed', integer=True)
    log['timelimit'] = L.number(' seconds per run')
    log['memlimit'] = L.number(' MB per run')
    log['runcount'] = -1
    if (L.peek() or '').endswith(' runs per planner'):
        log['runcount'] = L.count(' runs per planner')
    log['totaltime'] = L.number(' seconds spent to collect the data')
    if not log['totaltime'] >= 0:
        L.fail('negative total time')
    log['enums'] = {}
    if (L.peek() or '').endswith(' enum type'):
        for _ in range(L.count(' enum type')):
            parts = L.next('an enum').split('|')
            if len(parts) < 2 or not parts[0]:
                L.fail('expected "name|value|value..."')
            log['enums'][parts[0]] = parts[1:]
    log['planners'] = []
    for _ in range(L.count(' planners')):
        p = {'name': L.next('a planner name')}
        if not p['name'] or ' ' in p['name']:
            L.fail('planner name %r' % p['name'])
        p['common'] = []
        for _ in range(L.count(' common properties')):
            line = L.next('a common property')
            if ' = ' not in line:
                L.fail('expected "name = value"')
            p['common'].append(line)
        p['props'] = []
        for _ in range(L.count(' properties for each run')):
            words = L.next('a run property').split()
            if len(words) < 2 or words[-1] not in ('REAL', 'INTEGER', 'BOOLEAN', 'ENUM'):
                L.fail('expected "name TYPE" with TYPE REAL, INTEGER, BOOLEAN or ENUM')
            name = '_'.join(words[:-1])
            if words[-1] == 'ENUM' and name not in log['enums']:
                L.fail('ENUM property %r has no enum type' % name)
            p['props'].append((name, words[-1]))
        p['runs'] = []
        for _ in range(L.count(' runs')):
            line = L.next('a run')
            if not line.endswith('; '):
                L.fail('a run line ends with "; "')
            values = line.split('; ')[:-1]
            if len(values) != len(p['props']):
                L.fail('%d values for %d properties' % (len(values), len(p['props'])))
            run = {}
            for (name, typ), v in zip(p['props'], values):
                if v == '':
                    run[name] = None
                    continue
                try:
                    if typ == 'REAL':
                        x = float(v)
                    elif typ in ('INTEGER', 'ENUM'):
                        x = int(v)
                    else:
                        x = int(v)
                        if x not in (0, 1):
                            raise ValueError
                except ValueError:
                    L.fail('%s %r is not a %s' % (name, v, typ))
                if typ == 'ENUM' and not 0 <= x < len(log['enums'][name]):
                    L.fail('%s %d outside its enum' % (name, x))
                run[name] = x
            p['runs'].append(run)
        if log['runcount'] >= 0 and len(p['runs']) != log['runcount']:
            L.fail('%d runs, the preamble says %d per planner' % (len(p['runs']), log['runcount']))
        if L.next('"."') != '.':
            L.fail('expected "." after the runs (progress properties are not expected here)')
        log['planners'].append(p)
    if L.peek() is not None:
        L.i += 1
        L.fail('text after the last planner')
    return log


def load(db, log):
    """The tables and inserts of ompl_benchmark_statistics.py's readBenchmarkLog."""
    c = db.cursor()
    c.executescript("""CREATE TABLE IF NOT EXISTS experiments
        (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), totaltime REAL, timelimit REAL,
        memorylimit REAL, runcount INTEGER, version VARCHAR(128), hostname VARCHAR(1024),
        cpuinfo TEXT, date DATETIME, seed VARCHAR(24), setup TEXT);
        CREATE TABLE IF NOT EXISTS plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT,
        name VARCHAR(512) NOT NULL, settings TEXT);
        CREATE TABLE IF NOT EXISTS enums (name VARCHAR(512), value INTEGER, description TEXT,
        PRIMARY KEY (name, value));
        CREATE TABLE IF NOT EXISTS runs (id INTEGER PRIMARY KEY AUTOINCREMENT,
        experimentid INTEGER, plannerid INTEGER)""")
    for name, values in log['enums'].items():
        for j, v in enumerate(values):
            c.execute('INSERT OR IGNORE INTO enums VALUES (?,?,?)', (name, j, v))
    c.execute('INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version,'
              ' hostname, setup, seed) VALUES (?,?,?,?,?,?,?,?,?)',
              (log['name'], log['totaltime'], log['timelimit'], log['memlimit'], log['runcount'],
               log.get('version'), log['host'], log['setup'], str(log['seed'])))
    exp = c.lastrowid
    for p in log['planners']:
        c.execute('INSERT INTO plannerConfigs VALUES (?,?,?)', (None, p['name'], ';'.join(p['common'])))
        pid = c.lastrowid
        cols = [r[1] for r in c.execute('PRAGMA table_info(runs)')]
        for name, typ in p['props']:
            if name not in cols:
                c.execute('ALTER TABLE runs ADD %s %s' % (name, typ))
        names = ['experimentid', 'plannerid'] + [n for n, _ in p['props']]
        for run in p['runs']:
            c.execute('INSERT INTO runs (%s) VALUES (%s)' % (','.join(names), ','.join('?' * len(names))),
                      [exp, pid] + [run[n] for n, _ in p['props']])


def main(argv):
    logs, csv_path = [], None
    args = iter(argv)
    for a in args:
        if a == '--csv':
            csv_path = next(args, None)
        else:
            logs.append(a)
    if not logs:
        print('usage: check_ompl_log.py LOG... [--csv maps.csv]', file=sys.stderr)
        return 2
    db = sqlite3.connect(':memory:')
    parsed = []
    try:
        for path in logs:
            log = parse(path)
            load(db, log)
            parsed.append(log)
    except Bad as e:
        print('check_ompl_log: %s' % e, file=sys.stderr)
        return 1
    n_runs = db.execute('SELECT count(*) FROM runs').fetchone()[0]
    want = sum(len(p['runs']) for log in parsed for p in log['planners'])
    if n_runs != want:
        print('check_ompl_log: %d runs in the database, %d in the logs' % (n_runs, want), file=sys.stderr)
        return 1
    checked = 0
    if csv_path:
        rows = {}
        with open(csv_path) as f:
            for r in csv.DictReader(f):
                if r['part'] == 'maps' and r['planner'] in ('default', 'paper'):
                    rows[(r['map'], float(r['radius']), 'geometric_GADPP_' + r['planner'], int(r['seed']))] = r
        for log in parsed:
            mapname = log['name'].rsplit('_r', 1)[0]
            radius = log['props']['robot_radius'][1]
            for p in log['planners']:
                for run in p['runs']:
                    key = (mapname, radius, p['name'], run['seed'])
                    r = rows.get(key)
                    if r is None:
                        print('check_ompl_log: %s: no maps.csv row for %s' % (log['path'], key), file=sys.stderr)
                        return 1
                    ok = r['ok'] == '1'
                    same = (run['solved'] == int(ok) and math.isclose(run['time'] * 1000, float(r['time_ms']), rel_tol=1e-3, abs_tol=1e-3)
                            and (not ok or math.isclose(run['solution_length'], float(r['length']), rel_tol=1e-6)))
                    if not same:
                        print('check_ompl_log: %s: run %s differs from maps.csv: %s vs %s'
                              % (log['path'], key, run, dict(r)), file=sys.stderr)
                        return 1
                    checked += 1
    print('check_ompl_log: %d logs, %d planners, %d runs read as OMPL reads them%s'
          % (len(parsed), sum(len(l['planners']) for l in parsed), n_runs,
             ', %d matched against %s' % (checked, csv_path) if csv_path else ''))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
