#!/usr/bin/python3
"""The static Brazilian file loads the main job's disc: the subsections that
make the specimen (Specimen, Minerals, Intergranular) set the same entries to
the same values in both files.

usage: same_disc.py MAIN.prm STATIC.prm
"""
import sys

SPECIMEN_SUBSECTIONS = ('Specimen', 'Minerals', 'Intergranular')


def entries(path):
    """{(subsection, entry): value} of the top-level subsections named above."""
    found, stack = {}, []
    with open(path) as f:
        for number, raw in enumerate(f, 1):
            line = raw.split('#', 1)[0].strip()
            if not line:
                continue
            words = line.split(None, 1)
            if words[0] == 'subsection':
                stack.append(words[1].strip())
            elif words[0] == 'end':
                stack.pop()
            elif words[0] == 'set' and len(stack) == 1 and stack[0] in SPECIMEN_SUBSECTIONS:
                name, value = words[1].split('=', 1)
                found[(stack[0], ' '.join(name.split()))] = ' '.join(value.split())
    return found


def main():
    main_job, static = sys.argv[1:3]
    a, b = entries(main_job), entries(static)
    differences = sorted(set(a.items()) ^ set(b.items()))
    for (subsection, entry), value in differences:
        where = main_job if a.get((subsection, entry)) == value else static
        print('%s/%s = %s only in %s' % (subsection, entry, value, where))
    if differences:
        sys.exit('same_disc.py: the two files build different discs; make their Specimen, Minerals and '
                 'Intergranular subsections agree')
    print('same_disc.py: %d entries agree' % len(a))


if __name__ == '__main__':
    main()
