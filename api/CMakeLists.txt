# api library: see its sources
