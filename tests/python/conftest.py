"""pytest's setup of every test here: the tests' own git repositories stay their own.

Several tests make a repository in a temporary folder (`git init` there). git takes GIT_DIR and
its kin from the environment before the folder it runs in, and `git rebase --exec` and git's
hooks set them: a test run from one would init, commit in and mark bare the repository being
tested. They are dropped before any test runs.
"""

import os

for name in (
    "GIT_DIR",
    "GIT_WORK_TREE",
    "GIT_INDEX_FILE",
    "GIT_OBJECT_DIRECTORY",
    "GIT_COMMON_DIR",
    "GIT_PREFIX",
):
    os.environ.pop(name, None)
