"""What acts on the aircraft and the team besides the controller: disturbances."""
