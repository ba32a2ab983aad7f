"""Runs the a3d-bench command line (the app lives in a3d_bench/cli.py)."""
from a3d_bench.cli import main

if __name__ == "__main__":
    main()
