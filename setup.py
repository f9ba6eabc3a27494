"""Packaging glue: the top-level data folders ship inside the wheel as ``sas.assets.*``, and the
IK's compiled step is built.

The repository keeps ``grammar/``, ``ltm/`` and ``robots/`` at its root (where users look for
them), while an installed ``sas`` must still find them; mapping each folder to a data-only
subpackage makes ``importlib.resources`` find them in editable and non-editable installs alike.

The whole-body IK's step (sas/robot/_ik_kernel.c) is plain C against Python's own headers,
built in a second or so. It is compiled without contraction into fused multiply-adds, so that
its numbers do not depend on whether the compiler targets a CPU that has them. In a work tree
without an install, ``python setup.py build_ext --inplace`` builds it.
"""

from setuptools import Extension, find_packages, setup

DATA_FOLDERS = {"grammar": "grammar", "ltm": "ltm", "robots": "robots"}

setup(
    packages=find_packages(include=["sas", "sas.*"]) + [f"sas.assets.{n}" for n in DATA_FOLDERS],
    package_dir={f"sas.assets.{n}": folder for n, folder in DATA_FOLDERS.items()},
    package_data={
        **{f"sas.assets.{n}": ["**/*"] for n in DATA_FOLDERS},
        "sas.web": ["static/*"],  # the browser view's page
    },
    ext_modules=[
        Extension(
            "sas.robot._ik_kernel",
            sources=["sas/robot/_ik_kernel.c"],
            extra_compile_args=["-ffp-contract=off"],
        )
    ],
)
