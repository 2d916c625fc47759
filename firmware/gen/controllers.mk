# GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc mcu --write-sources`.
# The registered controllers (ansmc.controllers.names()) and the generated C the loop links.
CTRLS ?= smc ansmc_pid ansmc_itsm computed_torque super_twisting
GEN_STEMS := ansmc_model ansmc_smc ansmc_ctrl_smc ansmc_ansmc_pid ansmc_ctrl_ansmc_pid ansmc_ansmc_itsm ansmc_ctrl_ansmc_itsm ansmc_computed_torque ansmc_ctrl_computed_torque ansmc_super_twisting ansmc_ctrl_super_twisting
