"""The material stage: Ogden + QLV cord and Ogden pia fits, Table 1, virtual test curves."""
