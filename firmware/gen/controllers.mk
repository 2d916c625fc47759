# GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc mcu --write-sources`.
# The registered controllers (ansmc.controllers.names()).
CTRLS ?= smc ansmc_pid ansmc_itsm computed_torque super_twisting
