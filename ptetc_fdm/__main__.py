import sys

from ptetc_fdm.cli import main

sys.exit(main())
