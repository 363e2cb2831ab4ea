svr_test(stability_test
    SOURCES
        geometry_stability_test.cpp
        transfer_function_stability_test.cpp
        thin_features_stability_test.cpp
        label_silhouette_stability_test.cpp
    LIBS svr::render svr::store svr::builder svr::phantoms)
