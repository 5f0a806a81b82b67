import sys

from macrogen.cli import main

sys.exit(main())
