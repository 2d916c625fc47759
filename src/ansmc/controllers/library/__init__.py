"""The controllers that ship with ansmc, one module per law (or family), each defining
``CONTROLLERS``: a tuple of :class:`~ansmc.controllers.protocol.ControllerType`.

:mod:`ansmc.controllers.registry` registers every module of this package on first use, so a
new law is one new file here (or a plugin file outside ``src/``, see the registry).
"""
