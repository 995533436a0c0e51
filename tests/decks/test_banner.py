"""The executable's banner names the instruction set its build compiled for (MELTABLE_ARCH:
"-march=<value>", or "generic" for the compiler's default), and bench/suite.py reads it off a
log for its record (docs/performance.md), so that a figure says which build ran."""
import re
import sys
from pathlib import Path

from lmprun import workdir

from meltable_post.base.launch import REPO, lmp_executable
from meltable_post.drivers.run import run_deck

sys.path.insert(0, str(REPO / "bench"))
from suite import banner  # noqa: E402


def test_banner_names_the_instruction_set():
    wd = workdir("banner")
    (wd / "in.deck").write_text("units lj\n")
    _, text, _ = run_deck(wd / "in.deck", 1, wd)
    version = banner(text)
    assert re.fullmatch(r"LIGGGHTS-PUBLIC 3\.8\.0 \+ meltable \S+, (-march=\S+|generic)", version), version
    # the build beside the executable (a CMake build folder): its MELTABLE_ARCH in the banner
    cache = Path(lmp_executable()).resolve().parent / "CMakeCache.txt"
    arch = re.search(r"^MELTABLE_ARCH:STRING=(.*)$", cache.read_text(), re.M) if cache.exists() else None
    if arch:
        value = arch.group(1)
        built = f"-march={value}" if value else "generic"
        # native: "generic" where the compiler does not take it
        allowed = {built, "generic"} if value == "native" else {built}
        assert version.rsplit(", ", 1)[1] in allowed, (version, value)


def test_banner_of_a_log_without_one():
    assert banner("no banner here\n") == "unknown"
    assert banner("LIGGGHTS (Version X + meltable 1, generic)\nStep\n") == "X + meltable 1, generic"
