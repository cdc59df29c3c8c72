import matplotlib
from hypothesis import settings

matplotlib.use("Agg")

# The fuzz suites' budgets: "ci" (the default, run by `make test`) is small and derandomised,
# so every run draws the same inputs; "fuzz" (`make fuzz`) is long and random.
settings.register_profile("ci", max_examples=3, derandomize=True, database=None, deadline=None)
settings.register_profile("fuzz", max_examples=60, deadline=None)
settings.load_profile("ci")


def pytest_sessionfinish(session, exitstatus):
    import matplotlib.pyplot as plt

    plt.close("all")


def pytest_terminal_summary(terminalreporter):
    from fuzzing import CALLS

    total = CALLS["accepted"] + CALLS["refused"]
    if total:
        terminalreporter.write_line(
            f"fuzz: {total} generated inputs ({CALLS['accepted']} gave a finite result, "
            f"{CALLS['refused']} a named ValueError/TypeError)"
        )
