import sys

from sclint.cli import main

sys.exit(main())
