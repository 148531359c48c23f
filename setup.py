"""Package data of peri-shpb that lives outside python/peri_shpb: the decks (examples/) and
the potentials (potentials/) are copied into peri_shpb/share/ of the build, where
peri_shpb.resources finds them once installed. Everything else is in pyproject.toml.

setuptools' build files go to build/python (beside the plugin's CMake build), not into
python/ or the root."""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent
SHARED = ("examples/shpb/in.shpb", "examples/shpb/README.md", "examples/brazil/brazil.include",
          "examples/brazil/in.brazil_*", "examples/brazil/data/*.csv",
          "examples/brazil/data/README.md", "examples/pmb-rate/in.*", "potentials/*")


class BuildWithData(build_py):
    def run(self):
        super().run()
        share = Path(self.build_lib) / "peri_shpb" / "share"
        for pattern in SHARED:
            for source in sorted(HERE.glob(pattern)):
                if source.is_file():
                    target = share / source.relative_to(HERE)
                    target.parent.mkdir(parents=True, exist_ok=True)
                    shutil.copy2(source, target)


(HERE / "build" / "python").mkdir(parents=True, exist_ok=True)
setup(cmdclass={"build_py": BuildWithData},
      options={"build": {"build_base": "build/python"},
               "egg_info": {"egg_base": "build/python"}})
