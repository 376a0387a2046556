# An S175-like container ship: Lpp, B, d and C_b of the ITTC S-175 container ship as commonly quoted (175 m,
# 25.4 m, 9.5 m, 0.572); the LCB, KG, rudder, propeller and service speed are assumed for this example (not the
# S-175's). A fine hull inside Yoshimura & Masumoto's database (C_b 0.51 … 0.65): the input of
# `shipsym vessel estimate scenarios/vessels/s175_particulars.yaml -o s175.yaml --method yoshimura`
name: S175-like container ship (estimated)
lpp: 175 m
beam: 25.4 m
draught: 9.5 m
block_coefficient: 0.572
lcb_percent: -1.4
kg: 9.5 m
service_speed: 20 kn
rudder: {area: 33 m^2, span: 7.6 m}
propeller: {diameter: 6.5 m, pitch_ratio: 1.0, area_ratio: 0.7, blades: 5}
