"""The paper's impact studies: mesh convergence, pellet velocity and pia thickness."""
