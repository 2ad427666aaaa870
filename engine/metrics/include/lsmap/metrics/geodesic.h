#pragma once
/// @file geodesic.h
/// Transitional: EdgeGraphGeodesics moved to lsmap/mesh/geodesic.h (module
/// mesh), where enrich's Dijkstra Voronoi and metrics share it. Include that
/// header; this one goes once no branch includes it.

#include "lsmap/mesh/geodesic.h"
