"""The oracle's search size per task: pull's default is wider (SEARCH_SCALE), explicit counts are
used as given, and the identity a cell stores names the counts searched on its task, so a change of
the search makes exactly the cells of the tasks it touches stale."""
from a3d_bench.methods import make_method
from a3d_bench.methods.oracle import DEFAULT_COUNTS, SEARCH_SCALE


def test_pull_and_screw_search_wider_and_the_other_tasks_keep_their_counts():
    oracle = make_method("oracle")
    for task in ("pull", "screw"):
        assert SEARCH_SCALE[task] > 1
        assert oracle.counts(task) == {k: v * SEARCH_SCALE[task] for k, v in DEFAULT_COUNTS.items()}
        assert oracle.identity(task)["n_random"] == 16 * SEARCH_SCALE[task]
        assert oracle.identity(task)["revision"] == 2
    for task in ("push", "pickup"):
        assert oracle.counts(task) == DEFAULT_COUNTS
    # the identity stored before the wider search (revision 1) is still the push identity
    assert oracle.identity("push") == {"seed": 0, "n_random": 16, "n_heuristic": 8, "n_spread": 16, "revision": 1}


def test_explicit_counts_are_used_on_every_task_and_the_blind_oracle_shares_the_search():
    small = make_method("oracle", n_random=3, n_heuristic=2, n_spread=1)
    assert small.counts("pull") == small.counts("screw") == {"n_random": 3, "n_heuristic": 2, "n_spread": 1}
    blind = make_method("oracle-blind")
    assert blind.counts("pull") == make_method("oracle").counts("pull")
    assert blind.identity("pull")["n_draws"] == 4
