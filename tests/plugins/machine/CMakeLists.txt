# The machine plugin: the chucking cell of paper Fig. 3 against the simulated machining station.
cellnet_add_test_binary(test_machine machine cellnet_machine_io)
add_dependencies(test_machine cellnet cellnet_machine cellnet_scripted)
