"""python -m drlf: the package's version and where it lives (the command line is the C++ drlf)."""

import argparse
import os
import sys


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m drlf",
        description="drlf's Python module. The command line is the C++ program drlf "
                    "(build/apps/drlf/drlf); from Python: import drlf (docs/python.md).")
    parser.add_argument("--version", action="store_true",
                        help="print the library's version (drlf.__version__) and exit")
    args = parser.parse_args(argv)
    import drlf
    if args.version:
        print(f"drlf {drlf.__version__}")
    else:
        print(f"drlf {drlf.__version__} at {os.path.dirname(drlf.__file__)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
