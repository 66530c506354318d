#!/usr/bin/python3
"""The static Brazilian file loads the main job's disc: the subsections that
make the specimen (Specimen, Minerals, Intergranular) set the same entries to
the same values in both files.

usage: same_disc.py MAIN.prm STATIC.prm [WHAT]

WHAT, comma-separated, names the subsections ("Minerals") or single entries
("Specimen/Radius mean") to compare instead; the uniaxial block shares the
disc's material but not its shape.
"""
import sys

SPECIMEN_SUBSECTIONS = ('Specimen', 'Minerals', 'Intergranular')


def entries(path, subsections=SPECIMEN_SUBSECTIONS, single=()):
    """{(subsection, entry): value} of the top-level subsections named, and of
    the single (subsection, entry) pairs."""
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
            elif words[0] == 'set' and len(stack) == 1:
                name, value = words[1].split('=', 1)
                key = (stack[0], ' '.join(name.split()))
                if stack[0] in subsections or key in single:
                    found[key] = ' '.join(value.split())
    return found


def main():
    main_job, static = sys.argv[1:3]
    subsections, single = SPECIMEN_SUBSECTIONS, ()
    if len(sys.argv) > 3:
        what = [w.strip() for w in sys.argv[3].split(',') if w.strip()]
        subsections = tuple(w for w in what if '/' not in w)
        single = tuple(tuple(w.split('/', 1)) for w in what if '/' in w)
    a, b = entries(main_job, subsections, single), entries(static, subsections, single)
    differences = sorted(set(a.items()) ^ set(b.items()))
    for (subsection, entry), value in differences:
        where = main_job if a.get((subsection, entry)) == value else static
        print('%s/%s = %s only in %s' % (subsection, entry, value, where))
    if differences:
        sys.exit('same_disc.py: the two files build different specimens; make the entries above agree')
    print('same_disc.py: %d entries agree' % len(a))


if __name__ == '__main__':
    main()
