"""Co-simulation: FMI 2.0 and 3.0 FMUs of a scenario (`shipsym fmu`), Co-Simulation and Model Exchange, with the
compiled model inside and no Python."""
