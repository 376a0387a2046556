"""Virtual towing tank: captive manoeuvring tests by the forcing method, and MMG coefficients identified back
from them. `programme` reads a captive-test file, `carriage` turns a test into prescribed motions,
`run` runs the tests and reduces them to steady values, `identify` fits the MMG coefficients, `measured`
reads captive data measured elsewhere."""
