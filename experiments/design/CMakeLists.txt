# vfe::design: `vfe design`: the shortest drive plan that reaches accuracy targets (or the best plan
# for a time budget), searched with NLopt over segment templates and scored by vfe predict.
find_package(NLopt REQUIRED)
vfe_module(design vfe::sweep NLopt::nlopt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
           OpenMP::OpenMP_CXX)
