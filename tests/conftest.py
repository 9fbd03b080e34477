import pytest

from saltpipe.params import PAPER_REBOUND_LAW, Flow


@pytest.fixture
def law():
    return PAPER_REBOUND_LAW


@pytest.fixture
def paper_flow():
    """The paper's main case (§3): St = 100, Sh = 0.05."""
    return Flow(St=100.0, Sh=0.05)
