#!/usr/bin/python3
"""`kolsky bench` refuses counts it cannot honour, with exit 2 and one line
naming the option, the value and the range, before it allocates anything:
a count too large for memory or for its type, a negative or signed count,
zero, a number that is not whole. A count in range runs exactly as asked.

usage: bench_arguments_test.py KOLSKY
"""
import subprocess
import sys

REFUSED = [
    (['bench', 'dem', '--particles', '10000000000'], "--particles '10000000000': expected a whole number from 1 to"),
    (['bench', 'dem', '--particles', '-5'], "--particles '-5': expected a positive whole number"),
    (['bench', 'dem', '--particles', '+5'], "--particles '+5': expected a positive whole number"),
    (['bench', 'dem', '--particles', '1e4'], "--particles '1e4': expected a positive whole number"),
    (['bench', 'dem', '--steps', '4294967297'], "--steps '4294967297': expected a whole number from 1 to"),
    (['bench', 'dem', '--steps', '99999999999999999999999'], "the size asked for is larger"),
    (['bench', 'dem', '--threads', '0'], "--threads '0': expected a whole number from 1 to 256"),
    (['bench', 'fem', '--cells', '0000'], "--cells '0000': expected a whole number from 1 to"),
]


def main():
    kolsky = sys.argv[1]
    failures = []
    for args, message in REFUSED:
        run = subprocess.run([kolsky] + args, capture_output=True, text=True, timeout=60)
        lines = run.stderr.strip().splitlines()
        if run.returncode != 2 or len(lines) != 1 or message not in lines[0]:
            failures.append('%s: exit %d, stderr %r; expected exit 2 and one line with %r'
                            % (' '.join(args), run.returncode, run.stderr, message))
    run = subprocess.run([kolsky, 'bench', 'dem', '--particles', '0400', '--steps', '7', '--threads', '1'],
                         capture_output=True, text=True, timeout=120)
    if run.returncode != 0 or 'steps = 7 ' not in run.stdout:
        failures.append('bench dem --particles 0400 --steps 7: exit %d, output %r; expected 7 steps'
                        % (run.returncode, run.stdout))
    for f in failures:
        print('FAILED:', f)
    print('%d passed, %d failed' % (len(REFUSED) + 1 - len(failures), len(failures)))
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
