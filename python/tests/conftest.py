"""Shared paths: the data (CONCORD_DATA_DIR), the sources and the built command-line tool (CONCORD_TOOL),
as ctest sets them (python/CMakeLists.txt); run by hand, the defaults are the source tree and build/."""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.environ.get("CONCORD_SOURCE_DIR", os.path.normpath(os.path.join(HERE, "..", "..")))
DATA_DIR = os.environ.get("CONCORD_DATA_DIR", os.path.join(SOURCE_DIR, "tests", "data"))
TOOL = os.environ.get("CONCORD_TOOL", os.path.join(SOURCE_DIR, "build", "concord"))
sys.path.insert(0, HERE)  # robotarium_reference
