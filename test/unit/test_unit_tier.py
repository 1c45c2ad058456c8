"""The unit tier on its own reaches neither an engine nor ROS (test/conftest.py)."""
import importlib

import pytest

from conftest import NOT_IN_UNIT_TESTS


@pytest.mark.parametrize("module", NOT_IN_UNIT_TESTS)
def test_engines_and_ros_cannot_be_imported(request, module):
    if not request.config.unit_only:
        pytest.skip("the tier is sealed only when it runs alone (make test-unit)")
    with pytest.raises(ImportError):
        importlib.import_module(module)
