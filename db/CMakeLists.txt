# db library: see its sources
