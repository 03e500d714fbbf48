# SPDX-License-Identifier: Apache-2.0
# The hand: grasping, proximity, and the slip fault against the simulated world.
cellnet_add_test_binary(test_hand hand cellnet_hand_sim)
