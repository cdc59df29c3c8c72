import matplotlib

matplotlib.use("Agg")


def pytest_sessionfinish(session, exitstatus):
    import matplotlib.pyplot as plt

    plt.close("all")
