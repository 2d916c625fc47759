"""Identification of the robot's dynamic parameters from logged data.

Pipeline order: :mod:`.base` (identifiable combinations of the standard
parameters of :mod:`ansmc.derive.regressor`), then the excitation design, the
log reader and filters, the estimators, and the report and robot file.
"""
