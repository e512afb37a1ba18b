# server library: see its sources
