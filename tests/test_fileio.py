"""Atomic writes: nothing at the target until the block succeeds; no-overwrite mode keeps a
file that exists or appears meanwhile."""

import pytest

from aquarium.fileio import atomic_path


def test_the_file_appears_only_when_the_block_succeeds(tmp_path):
    path = tmp_path / "out.txt"
    with pytest.raises(ValueError), atomic_path(path) as tmp:
        tmp.write_text("half")
        assert not path.exists()
        raise ValueError("failed mid-way")
    assert list(tmp_path.iterdir()) == []
    with atomic_path(path) as tmp:
        tmp.write_text("whole")
    assert path.read_text() == "whole"
    with atomic_path(path) as tmp:  # the default replaces
        tmp.write_text("again")
    assert path.read_text() == "again"


def test_no_overwrite_refuses_an_existing_file(tmp_path):
    path = tmp_path / "out.txt"
    path.write_text("kept")
    with pytest.raises(FileExistsError), atomic_path(path, overwrite=False):
        pass
    assert path.read_text() == "kept" and list(tmp_path.iterdir()) == [path]


def test_no_overwrite_keeps_a_file_that_appears_while_writing(tmp_path):
    path = tmp_path / "out.txt"
    with pytest.raises(FileExistsError), atomic_path(path, overwrite=False) as tmp:
        tmp.write_text("mine")
        path.write_text("theirs")  # another writer takes the name first
    assert path.read_text() == "theirs" and list(tmp_path.iterdir()) == [path]


def test_no_overwrite_writes_a_free_name(tmp_path):
    path = tmp_path / "out.txt"
    with atomic_path(path, overwrite=False) as tmp:
        tmp.write_text("new")
    assert path.read_text() == "new" and list(tmp_path.iterdir()) == [path]
