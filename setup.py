"""Packaging glue: the top-level data folders ship inside the wheel as ``sas.assets.*``.

The repository keeps ``grammar/``, ``ltm/`` and ``robots/`` at its root (where users look for
them), while an installed ``sas`` must still find them; mapping each folder to a data-only
subpackage makes ``importlib.resources`` find them in editable and non-editable installs alike.
"""

from setuptools import find_packages, setup

DATA_FOLDERS = {"grammar": "grammar", "ltm": "ltm", "robots": "robots"}

setup(
    packages=find_packages(include=["sas", "sas.*"]) + [f"sas.assets.{n}" for n in DATA_FOLDERS],
    package_dir={f"sas.assets.{n}": folder for n, folder in DATA_FOLDERS.items()},
    package_data={
        **{f"sas.assets.{n}": ["**/*"] for n in DATA_FOLDERS},
        "sas.web": ["static/*"],  # the browser view's page
    },
)
