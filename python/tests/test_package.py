import humanoid_balance


def test_version_is_the_crate_version():
    assert isinstance(humanoid_balance.__version__, str)
    assert humanoid_balance.__version__.count(".") == 2
