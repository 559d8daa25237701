# The event-driven engine (issue 4): library sandswim_edmd, CLI sandswim-edmd,
# Python module sandswim._edmd.  No LAMMPS dependency.
