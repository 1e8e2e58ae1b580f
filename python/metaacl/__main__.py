"""`python -m metaacl --version`: the package's version and the commit it was built from."""
import argparse
import sys

from . import _metaacl


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m metaacl",
        description="metaacl's Python package: teachers, the history H and environments. "
                    "Experiments run with the `metaacl` command-line tool.")
    parser.add_argument("--version", action="store_true", help="print the version and exit")
    args = parser.parse_args(argv)
    if args.version:
        print("metaacl %s (commit %s)" % (_metaacl.__version__, _metaacl.__commit__))
        return 0
    parser.print_help()
    return 0


if __name__ == "__main__":
    sys.exit(main())
