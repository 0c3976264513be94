"""`python -m shaftcheck` runs the command-line interface."""

from shaftcheck.cli import main

if __name__ == "__main__":
    main()
