# sources of the study module are added to libstv here
