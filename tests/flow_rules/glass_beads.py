"""The shipped glass-bead material and its flow rule h_stop(θ), shared by the flow-rule tests."""

from camber.flow_rules import material

GLASS = material("glass-beads")
RULE = GLASS.flow_rule
