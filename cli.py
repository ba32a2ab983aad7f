"""Runs the a3d-bench command line (the app lives in a3d_bench/cli/, one module per command group)."""
from a3d_bench.cli import main

if __name__ == "__main__":
    main()
