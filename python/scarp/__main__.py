"""python3 -m scarp plot OUTDIR [...]: the pictures of a run (scarp.plot)."""
import sys

from . import plot


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] != "plot":
        print("usage: python3 -m scarp plot OUTDIR [--out DIR] [--frames FIRST:LAST] [--fps N]", file=sys.stderr)
        return 2
    return plot.main(argv[1:])


if __name__ == "__main__":
    sys.exit(main())
