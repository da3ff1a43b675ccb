"""Converters to other libraries, imported on demand (optional dependencies).

- :mod:`robotik.interop.pinocchio`: ``to_pinocchio(robot) -> (pin.Model, tool_frame_id)``
  (needs the ``pin`` package; ``pip install robotik[pinocchio]``).

Importing :mod:`robotik.interop` itself needs none of them.

>>> import robotik.interop
>>> robotik.interop.__all__
[]
"""

__all__: list[str] = []
