"""python -m tetcast import FILE -o OUT.tcm (tetcast/importer.py)."""

import sys

from tetcast import importer

USAGE = "usage: python -m tetcast import FILE -o OUT.tcm [--scalar NAME]"

if __name__ == "__main__":
    if len(sys.argv) < 2 or sys.argv[1] != "import":
        print(USAGE, file=sys.stderr)
        sys.exit(2)
    sys.exit(importer.main(sys.argv[2:]))
