"""Build steps of `pip install .` (pyproject.toml's [tool.setuptools.cmdclass]); not used at
run time.

The decks (examples/) and potentials (potentials/) live outside python/peri_shpb: build_py
copies them into peri_shpb/share/ of the build, where peri_shpb.resources finds them once
installed. setuptools' own files go to build/python (beside the plugin's CMake build) rather
than into python/ and the top of build/."""

import shutil
from pathlib import Path

from setuptools.command.build import build
from setuptools.command.build_py import build_py
from setuptools.command.egg_info import egg_info

SOURCE = Path(__file__).resolve().parents[2]
BUILD_BASE = "build/python"
SHARED = ("examples/shpb/in.shpb", "examples/shpb/README.md", "examples/brazil/brazil.include",
          "examples/brazil/in.brazil_*", "examples/brazil/data/*.csv",
          "examples/brazil/data/README.md", "examples/pmb-rate/in.*", "potentials/*")


class Build(build):
    def initialize_options(self):
        super().initialize_options()
        self.build_base = BUILD_BASE


class EggInfo(egg_info):
    def initialize_options(self):
        super().initialize_options()
        (SOURCE / BUILD_BASE).mkdir(parents=True, exist_ok=True)
        self.egg_base = BUILD_BASE


class BuildWithData(build_py):
    def run(self):
        super().run()
        share = Path(self.build_lib) / "peri_shpb" / "share"
        for pattern in SHARED:
            for source in sorted(SOURCE.glob(pattern)):
                if source.is_file():
                    target = share / source.relative_to(SOURCE)
                    target.parent.mkdir(parents=True, exist_ok=True)
                    shutil.copy2(source, target)
