# Host plant: aircraft, wheels, tyres, EMA/EMAC, sensors (C++17, Eigen).
