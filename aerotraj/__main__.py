"""``python -m aerotraj COMMAND ...``: the console without an installed ``aerotraj`` script."""
import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
