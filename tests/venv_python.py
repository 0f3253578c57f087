"""The Python of build/venv (`make test` builds it from bench/requirements.txt: numpy, scipy,
matplotlib), for the checks that need those packages."""
import os


def venv_python(build_dir):
    """venv/bin/python of build_dir or the nearest folder above it (build/sanitize finds
    build/venv), or None."""
    folder = os.path.abspath(build_dir)
    while folder != os.path.dirname(folder):
        candidate = os.path.join(folder, "venv", "bin", "python")
        if os.path.exists(candidate):
            return candidate
        folder = os.path.dirname(folder)
    return None
