"""`python -m flapopt`: the command line, as the `flapopt` command."""

from flapopt.cli import app

if __name__ == "__main__":
    app(prog_name="flapopt")
