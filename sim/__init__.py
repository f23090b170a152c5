"""Worlds tactree runs in: the MuJoCo harness cell (``sim``) and the kinematic ``dryrun``.

MuJoCo renders offscreen through EGL unless the user chose otherwise; the
choice must be made before ``mujoco`` is first imported, hence here.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
