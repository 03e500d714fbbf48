# SPDX-License-Identifier: Apache-2.0
# The simulated world that the device plugins share across processes.
cellnet_add_test_binary(test_sim_world sim cellnet_sim_world)
